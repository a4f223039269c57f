"""The rig picture for the README: mjcf/scene.xml rendered headless by MuJoCo, its parts labelled.

Off-screen rendering without a display needs an OpenGL that works headless:
``MUJOCO_GL=egl`` (Mesa's libEGL, present on this project's Debian base
image; software rasterised, deterministic run to run) is tried first, then
``osmesa``.  If neither loads, the stage keeps the committed PNG (the output
is ``persist: true`` in dvc.yaml) and says so, rather than failing the whole
pipeline for a picture.  The image is taken at rest with the tendons (the
springs) drawn.

The parts are labelled as the thesis's Fig. 4.2 ("scheme and states") names
them: the two masses and their positions, the suspension springs and damper
(k_s, c), the springs under the unsprung mass that stand for the tyre (k_t),
the road plate (x_r) and the two motors.  Each label's leader line ends on
the part: its position in the model projected through the camera.

Writes figures/fig_rig.png.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import matplotlib.image

from qcar.repro import paths, plotting, results

NAME = "fig_rig"

# Rendering runs in a child process: MUJOCO_GL must be set before mujoco is
# imported, and a backend that fails to load must not take this process down.
# The child also projects the labelled parts' positions to pixels (pinhole
# camera of vertical field of view fovy; MuJoCo's camera looks along its -z).
CHILD = r"""
import json
import sys
import mujoco
import numpy as np
from PIL import Image
scene, out, w, h, cam = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), sys.argv[5]
parts = json.loads(sys.argv[6])
m = mujoco.MjModel.from_xml_path(scene)
d = mujoco.MjData(m)
mujoco.mj_forward(m, d)
opt = mujoco.MjvOption()
opt.flags[mujoco.mjtVisFlag.mjVIS_TENDON] = 1
with mujoco.Renderer(m, h, w) as r:
    r.update_scene(d, camera=cam, scene_option=opt)
    img = r.render()
Image.fromarray(np.ascontiguousarray(img)).save(out, format="PNG", optimize=False)
c = m.camera(cam).id
R, pos = d.cam_xmat[c].reshape(3, 3), d.cam_xpos[c]
f = 0.5 * h / np.tan(np.radians(m.cam_fovy[c]) / 2)
pixels = {}
for key, (kind, names, offset) in parts.items():
    get = d.geom if kind == "geom" else d.site
    p = np.mean([get(n).xpos for n in names], axis=0) + np.asarray(offset)
    x, y, z = R.T @ (p - pos)
    pixels[key] = [float(w / 2 + f * x / -z), float(h / 2 - f * y / -z)]
print(json.dumps(pixels))
"""

# label -> (what its leader line points at: geoms or sites, whose mean position is used, plus an offset [m];
# which side the label sits).  The spring pair nearest the camera (index 2) is the one pointed at; the road
# plate at its front face, since its centre hides the lower motor below it.
PARTS = {
    "sprung mass m_s, position x_s\n(accelerometer: body acceleration)": ("geom", ["sprung_plate"], (0, 0, 0), "left"),
    "upper motor: actuator force u\nbetween the masses": ("geom", ["upper_motor_stator"], (0, 0, 0), "right"),
    "suspension springs k_s\n(and damper c, between the masses)": (
        "site", ["upper_spring_bottom_2", "upper_spring_top_2"], (0, 0, 0), "right"),
    "unsprung mass m_u, position x_u": ("geom", ["unsprung_plate"], (0, 0, 0), "left"),
    "springs k_t (the tyre)": ("site", ["road_spring_2", "road_spring_top_2"], (0, 0, 0), "right"),
    "road plate, displacement x_r": ("geom", ["road_plate"], (-0.09, -0.19, 0), "left"),
    "lower motor (under the road plate):\ndrives the road plate": ("geom", ["lower_motor_stator"], (0, 0, 0), "right"),
}


def annotate(raw: Path, pixels: dict[str, list[float]], out: Path) -> None:
    """The rendered picture with each part's label in the margin and a leader line to the part."""
    img = matplotlib.image.imread(raw)
    h, w = img.shape[:2]
    fig, ax = plotting.figure(figsize=(9.0, 7.2))
    ax.imshow(img, extent=(0, w, h, 0))
    ax.set(xlim=(0, w), ylim=(h, 0))
    ax.axis("off")
    sides = {"left": [], "right": []}
    for label, (*_, side) in PARTS.items():
        sides[side].append(label)
    for side, labels in sides.items():
        # labels top to bottom in the order of the parts' heights, so that leader lines do not cross
        labels.sort(key=lambda k: pixels[k][1])
        x_text = -0.06 * w if side == "left" else 1.06 * w
        for i, label in enumerate(labels):
            y_text = h * (0.12 + 0.76 * i / max(len(labels) - 1, 1))
            ax.annotate(label, xy=pixels[label], xytext=(x_text, y_text), textcoords="data", fontsize=8.5,
                        ha="right" if side == "left" else "left", va="center", annotation_clip=False,
                        arrowprops={"arrowstyle": "-", "color": "0.15", "lw": 0.9, "shrinkA": 3, "shrinkB": 0},
                        bbox={"boxstyle": "round,pad=0.25", "fc": "white", "ec": "0.6", "lw": 0.6})
            ax.plot(*pixels[label], "o", ms=3.5, color="0.15")
    ax.set_title("The simulated rig (mjcf/scene.xml), labelled as the thesis's Fig. 4.2", fontsize=10)
    plotting.save(fig, out)


def main() -> None:
    p = results.params(NAME)
    out = paths.figure(NAME)
    scene = paths.ROOT / "mjcf" / "scene.xml"
    parts = json.dumps({k: [kind, names, list(offset)] for k, (kind, names, offset, _) in PARTS.items()})
    errors = []
    with tempfile.TemporaryDirectory() as tmp:
        raw = Path(tmp) / "render.png"
        for backend in ("egl", "osmesa"):
            env = dict(os.environ, MUJOCO_GL=backend, PYOPENGL_PLATFORM=backend)
            proc = subprocess.run([sys.executable, "-c", CHILD, str(scene), str(raw), str(p["width_px"]),
                                   str(p["height_px"]), p["camera"], parts], env=env, capture_output=True, text=True,
                                  timeout=120)
            if proc.returncode == 0:
                annotate(raw, json.loads(proc.stdout.strip().splitlines()[-1]), out)
                print(f"rendered {out.relative_to(paths.ROOT)} with MUJOCO_GL={backend}")
                return
            errors.append(f"{backend}: {proc.stderr.strip().splitlines()[-1] if proc.stderr.strip() else proc.returncode}")
    if out.exists():
        print("no headless OpenGL available (" + "; ".join(errors) + f"); keeping the committed {out.name}")
        return
    raise results.StageError("no headless OpenGL available and no committed picture: " + "; ".join(errors))


if __name__ == "__main__":
    plotting.use_pipeline_backend()
    main()
