# SPDX-License-Identifier: BSD-3-Clause
# Tests of the `ordo` tool's own sources (label: apps), each compiling the files of apps/ordo it
# tests: the scene outputs of `ordo run` (--snapshot, and --vtk when VTK was found).
find_package(nlohmann_json 3 REQUIRED)
set(ordo_app_dir ${PROJECT_SOURCE_DIR}/apps/ordo)

ordo_add_test(FOLDER apps SOURCE test_scene_snapshot.cpp
  LIBS Boost::program_options nlohmann_json::nlohmann_json)
target_sources(apps_test_scene_snapshot PRIVATE ${ordo_app_dir}/scene_snapshot.cpp
  ${ordo_app_dir}/cli.cpp ${ordo_app_dir}/interruption.cpp ${ordo_app_dir}/method_options.cpp)
target_include_directories(apps_test_scene_snapshot PRIVATE ${ordo_app_dir})

if(ordo_vtk)
  ordo_add_test(FOLDER apps SOURCE test_vtk_series.cpp
    LIBS VTK::CommonCore VTK::CommonDataModel VTK::CommonMisc VTK::IOXML)
  target_sources(apps_test_vtk_series PRIVATE ${ordo_app_dir}/vtk_series.cpp
    ${ordo_app_dir}/series_folder.cpp ${ordo_app_dir}/scene_frame.cpp
    ${ordo_app_dir}/output_files.cpp ${ordo_app_dir}/interruption.cpp)
  target_include_directories(apps_test_vtk_series PRIVATE ${ordo_app_dir})
  target_compile_definitions(apps_test_vtk_series PRIVATE ORDO_HAVE_VTK)
else()
  add_test(NAME apps.vtk_series
    COMMAND sh -c "echo 'apps.vtk_series skipped: ordo was built without VTK (install libvtk9-dev)'; exit 77")
  set_tests_properties(apps.vtk_series PROPERTIES LABELS apps SKIP_RETURN_CODE 77)
endif()
