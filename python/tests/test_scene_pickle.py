"""Scenes pickle with what they were built from (the scene file, or the builder's parts, and
the contents of every file read), so that a process that cannot read the original files
rebuilds the same scene and plans the same plans."""

import hashlib
import pickle
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import tetherplan

ROOT = Path(__file__).resolve().parents[2]
DEG = np.pi / 180.0
GOAL = tetherplan.pose([0.42, 0.12, 1.36], [0.0, 0.0, 0.0])

# Run in another process: unpickle the scene, plan with a fixed seed, print a digest of the
# waypoints and the scene's repr.
WORKER = """
import hashlib, pickle, sys
import numpy as np
scene = pickle.loads(open(sys.argv[1], "rb").read())
plan = scene.plan(seed=7)
digest = hashlib.sha256()
for s in plan.segments:
    digest.update(s.name.encode())
    digest.update(np.ascontiguousarray(s.waypoints).tobytes())
print(plan.certified, digest.hexdigest())
print(repr(scene))
"""


def digest(plan):
    d = hashlib.sha256()
    for s in plan.segments:
        d.update(s.name.encode())
        d.update(np.ascontiguousarray(s.waypoints).tobytes())
    return d.hexdigest()


def copied_assets(tmp_path):
    """A copy of the assets the test may delete: the pickles must not need it."""
    copy = tmp_path / "assets"
    shutil.copytree(ROOT / "assets", copy)
    return copy


def in_another_process(scene, tmp_path):
    """The output of WORKER on `scene`'s pickle, run from an empty folder."""
    pickled = tmp_path / "scene.pickle"
    pickled.write_bytes(pickle.dumps(scene))
    cwd = tmp_path / "elsewhere"
    cwd.mkdir()
    done = subprocess.run(
        [sys.executable, "-c", WORKER, str(pickled)], cwd=cwd, capture_output=True, text=True, timeout=120
    )
    assert done.returncode == 0, done.stderr
    return done.stdout.splitlines()


def test_a_loaded_scene_rebuilds_where_its_files_are_gone(tmp_path):
    assets = copied_assets(tmp_path)
    scene = tetherplan.Scene.load(assets / "scenes" / "paper.toml")
    expected = scene.plan(seed=7)
    shutil.rmtree(assets)
    result, scene_repr = in_another_process(scene, tmp_path)
    assert result == f"{expected.certified} {digest(expected)}"
    assert scene_repr == repr(scene)
    # And in this process, as a Ray worker on this machine would.
    again = pickle.loads(pickle.dumps(scene))
    assert again.joint_names == scene.joint_names and again.grasps == scene.grasps
    np.testing.assert_array_equal(again.goal, scene.goal)
    assert digest(again.plan(seed=7)) == digest(expected)


def test_a_built_scene_with_urdf_mesh_and_srdf_files_rebuilds_where_they_are_gone(tmp_path):
    assets = copied_assets(tmp_path)
    urdf = assets / "robots" / "ur3_dual.urdf"
    # An SRDF file and a mesh obstacle file, so that the pickle carries every kind of file.
    srdf = assets / "robots" / "pair.srdf"
    srdf.write_text(
        '<robot name="ur3_dual"><disable_collisions link1="left_base_link" link2="right_base_link" '
        'reason="Never"/></robot>'
    )
    mesh = assets / "robots" / "meshes" / "test_cube.stl"
    builder = (
        tetherplan.WorldBuilder()
        .urdf_file(urdf)
        .srdf_file(srdf)
        .group("left_arm", base_link="left_base_link", tip_link="left_tcp", ik="ur",
               home_deg=[15.0, -60.0, -120.0, -180.0, -120.0, 0.0])
        .group("right_arm", base_link="right_base_link", tip_link="right_tcp", ik="ur",
               home_deg=[-15.0, -120.0, 120.0, 0.0, 120.0, 180.0])
        .tool("screwdriver", mass_kg=0.3, center_of_mass=[0.0, 0.0, -0.03], connection_point=[0.0, 0.0, 0.075],
              shapes=[{"type": "cylinder", "radius": 0.016, "length": 0.15},
                      {"type": "cylinder", "radius": 0.004, "length": 0.10,
                       "pose": tetherplan.pose([0.0, 0.0, -0.125], [0.0, 0.0, 0.0])}],
              start=tetherplan.pose([0.38, 0.0, 1.32], [0.0, 0.0, 0.0]))
        .balancer(anchor=[0.38, 0.0, 1.85])
        .obstacle("cube", {"type": "mesh", "file": str(mesh), "scale": [0.05, 0.05, 0.05],
                           "pose": tetherplan.pose([0.9, 0.8, 1.2], [0.0, 0.0, 0.0])})
    )
    grasps = {
        "front": tetherplan.pose([0.0, 0.0, 0.0], [90 * DEG, 0.0, 90 * DEG]),
        "from_left": tetherplan.pose([0.0, 0.0, 0.0], [90 * DEG, 0.0, 0.0]),
        "from_right": tetherplan.pose([0.0, 0.0, 0.0], [-90 * DEG, 0.0, 0.0]),
    }
    scene = builder.build(GOAL, grasps=grasps, sampled_grasps=0)
    expected = scene.plan(seed=7)
    shutil.rmtree(assets)
    result, scene_repr = in_another_process(scene, tmp_path)
    assert result == f"{expected.certified} {digest(expected)}"
    assert "built" in scene_repr


def test_a_scene_from_urdf_text_pickles(tmp_path):
    text = (ROOT / "assets" / "robots" / "ur3_dual.urdf").read_text()
    scene = (
        tetherplan.WorldBuilder()
        .urdf(text)
        .group("left_arm", base_link="left_base_link", tip_link="left_tcp", ik="ur",
               home_deg=[15.0, -60.0, -120.0, -180.0, -120.0, 0.0])
        .tool("screwdriver", mass_kg=0.3, connection_point=[0.0, 0.0, 0.075],
              shapes=[{"type": "cylinder", "radius": 0.016, "length": 0.15}],
              start=tetherplan.pose([0.38, 0.0, 1.32], [0.0, 0.0, 0.0]))
        .balancer(anchor=[0.38, 0.0, 1.85])
        .build(GOAL, sampled_grasps=4)
    )
    again = pickle.loads(pickle.dumps(scene))
    assert again.arms == ["left_arm"] and again.grasps == scene.grasps
    np.testing.assert_array_equal(again.tool_start, scene.tool_start)


def test_a_corrupt_pickle_raises_the_loader_error():
    scene = tetherplan.Scene.load(ROOT / "assets" / "scenes" / "paper.toml")
    rebuild, (recipe, files, origin) = scene.__reduce__()
    broken = {path: (b"not toml [" if path.endswith(".toml") else data) for path, data in files.items()}
    with pytest.raises(tetherplan.SceneError, match="paper.toml"):
        rebuild(recipe, broken, origin)
    with pytest.raises(ValueError, match="^recipe: not a scene's recipe"):
        rebuild("{}", files, origin)
