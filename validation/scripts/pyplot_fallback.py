# SPDX-License-Identifier: BSD-3-Clause
# The plot scripts' one way to get matplotlib: this interpreter's, or a re-run of the script under
# /usr/bin/python3 (Debian's python3-matplotlib) when this interpreter lacks it; a clear error
# when neither has it.
import os
import sys


def import_pyplot(script):
    """matplotlib.pyplot (Agg backend); `script` names the caller in messages."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        return plt
    except ImportError:
        system = "/usr/bin/python3"
        if os.path.realpath(sys.executable) != os.path.realpath(system) and os.path.exists(system):
            print(f"{script}: {sys.executable} has no matplotlib; re-running with {system}",
                  file=sys.stderr)
            os.execv(system, [system] + sys.argv)
        sys.exit(f"{script}: matplotlib is not importable (apt install python3-matplotlib,"
                 " then run with /usr/bin/python3)")
