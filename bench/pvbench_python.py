"""Shared start-up for the bench scripts: run under Debian's python3, where VTK (python3-paraview) and matplotlib live."""
import os
import sys


def reexec_with_debian_python():
    # Debian's python3-paraview (VTK) and python3-matplotlib install into /usr/bin/python3; a pyenv or venv python3 earlier
    # on PATH cannot import them, so hand over to Debian's interpreter once.
    deb = "/usr/bin/python3"
    if os.path.realpath(sys.executable) != os.path.realpath(deb) and os.path.exists(deb) and not os.environ.get("PVBENCH_REEXEC"):
        os.environ["PVBENCH_REEXEC"] = "1"
        os.execv(deb, [deb] + sys.argv)
