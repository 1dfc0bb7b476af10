"""What a process pays before its first check: nothing compiled at import, and no import of the whole of VTK."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _child(code: str) -> dict:
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    run = subprocess.run(
        [sys.executable, "-c", textwrap.dedent(code)], env=env, capture_output=True, text=True, timeout=600
    )
    assert run.returncode == 0, run.stderr
    return json.loads(run.stdout.strip().splitlines()[-1])


def test_importing_shadekit_loads_no_kernel():
    """Kernels are compiled (or read from the cache) at their first call: a command pays only for those it uses."""
    out = _child(
        """
        import json, sys
        import shadekit
        from numba.core.registry import CPUDispatcher
        loaded = [
            f"{name}.{attr}"
            for name, module in list(sys.modules.items())
            if name.startswith("shadekit") and module is not None
            for attr, obj in vars(module).items()
            if isinstance(obj, CPUDispatcher) and obj.overloads
        ]
        print(json.dumps({"kernels": sum(isinstance(o, CPUDispatcher) for m in list(sys.modules.values())
                                         for o in vars(m).values()), "loaded": loaded}))
        """
    )
    assert out["kernels"] > 10 and out["loaded"] == []


def test_a_plotter_check_does_not_import_the_whole_of_vtk():
    """``import vtk`` loads every VTK module (over a second in each new process); shadekit uses vtkmodules."""
    out = _child(
        """
        import json, sys
        import pyvista as pv
        import shadekit as sk
        plotter = pv.Plotter(off_screen=True, window_size=(40, 30))
        plotter.add_mesh(pv.Sphere(), smooth_shading=True)
        passed = sk.crosscheck(plotter, shadings="phong").passed
        print(json.dumps({"passed": passed, "vtk": "vtk" in sys.modules}))
        """
    )
    assert out == {"passed": True, "vtk": False}


def test_the_first_render_of_a_new_process_draws_the_scene():
    """VTK's objects are its OpenGL classes even when nothing imported VTK's OpenGL module before shadekit."""
    out = _child(
        """
        import json
        import numpy as np
        import shadekit as sk
        scene = sk.Scene(sk.bunny(), lights=sk.Headlight(), window_size=(80, 60))
        first = sk.render_vtk(scene)
        print(json.dumps({"same": bool(np.array_equal(first, sk.render_vtk(scene))),
                          "covered": int((first != first[0, 0]).any(axis=2).sum())}))
        """
    )
    assert out["same"] and out["covered"] > 500
