"""The rig picture for the README: mjcf/scene.xml rendered headless by MuJoCo.

Off-screen rendering without a display needs an OpenGL that works headless:
``MUJOCO_GL=egl`` (Mesa's libEGL, present on this project's Debian base
image; software rasterised, deterministic run to run) is tried first, then
``osmesa``.  If neither loads, the stage keeps the committed PNG (the output
is ``persist: true`` in dvc.yaml) and says so, rather than failing the whole
pipeline for a picture.  The image is taken at rest with the tendons (the
springs) drawn.

Writes figures/fig_rig.png.
"""

from __future__ import annotations

import os
import subprocess
import sys

from qcar.repro import paths, results

NAME = "fig_rig"

# Rendering runs in a child process: MUJOCO_GL must be set before mujoco is
# imported, and a backend that fails to load must not take this process down.
CHILD = r"""
import sys
import mujoco
import numpy as np
from PIL import Image
scene, out, w, h, cam = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), sys.argv[5]
m = mujoco.MjModel.from_xml_path(scene)
d = mujoco.MjData(m)
mujoco.mj_forward(m, d)
opt = mujoco.MjvOption()
opt.flags[mujoco.mjtVisFlag.mjVIS_TENDON] = 1
with mujoco.Renderer(m, h, w) as r:
    r.update_scene(d, camera=cam, scene_option=opt)
    img = r.render()
Image.fromarray(np.ascontiguousarray(img)).save(out, format="PNG", optimize=False)
"""


def main() -> None:
    p = results.params(NAME)
    out = paths.figure(NAME)
    scene = paths.ROOT / "mjcf" / "scene.xml"
    errors = []
    for backend in ("egl", "osmesa"):
        env = dict(os.environ, MUJOCO_GL=backend, PYOPENGL_PLATFORM=backend)
        with results.output_file(out) as tmp:
            proc = subprocess.run([sys.executable, "-c", CHILD, str(scene), str(tmp), str(p["width_px"]),
                                   str(p["height_px"]), p["camera"]], env=env, capture_output=True, text=True,
                                  timeout=120)
            if proc.returncode != 0:
                tmp.unlink(missing_ok=True)
        if proc.returncode == 0:
            print(f"rendered {out.relative_to(paths.ROOT)} with MUJOCO_GL={backend}")
            return
        errors.append(f"{backend}: {proc.stderr.strip().splitlines()[-1] if proc.stderr.strip() else proc.returncode}")
    if out.exists():
        print("no headless OpenGL available (" + "; ".join(errors) + f"); keeping the committed {out.name}")
        return
    raise results.StageError("no headless OpenGL available and no committed picture: " + "; ".join(errors))


if __name__ == "__main__":
    main()
