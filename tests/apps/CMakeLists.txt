# SPDX-License-Identifier: BSD-3-Clause
# Tests of the `ordo` tool's own sources (label: apps), on the library of those sources
# (ordo_tool, apps/ordo/CMakeLists.txt): the lossless results JSON, the merge of converge's
# per-method units, the scene outputs of `ordo run` (--snapshot, and --vtk
# when VTK was found).
ordo_add_test(FOLDER apps SOURCE test_scene_snapshot.cpp LIBS ordo_tool)
ordo_add_test(FOLDER apps SOURCE test_results_json.cpp LIBS ordo_tool)
ordo_add_test(FOLDER apps SOURCE test_results_file.cpp LIBS ordo_tool)
ordo_add_test(FOLDER apps SOURCE test_converge_units.cpp LIBS ordo_tool)

if(ordo_vtk)
  ordo_add_test(FOLDER apps SOURCE test_vtk_series.cpp
    LIBS ordo_tool VTK::CommonCore VTK::CommonDataModel VTK::CommonMisc VTK::IOXML)
  target_compile_definitions(apps_test_vtk_series PRIVATE ORDO_HAVE_VTK)
else()
  add_test(NAME apps.vtk_series
    COMMAND sh -c "echo 'apps.vtk_series skipped: ordo was built without VTK (install libvtk9-dev)'; exit 77")
  set_tests_properties(apps.vtk_series PROPERTIES LABELS apps SKIP_RETURN_CODE 77)
endif()
