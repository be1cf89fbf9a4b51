"""MCAP logs of tawbc-collect --mcap, read back with the mcap reader: topics, counts, values."""

from __future__ import annotations

import json

import numpy as np
import pytest
from conftest import SMALL_RUN

from tawbc_data.collect import CollectConfig, collect
from tawbc_data.dataset import features as F
from tawbc_data.dataset import load
from tawbc_data.dataset.mcap_log import mcap_path
from tawbc_data.sim.rotations import quat_xyzw, yaw_from_quat
from tawbc_data.sim.sensing import extero_points

SCHEMAS = {
    "/scene/terrain": "foxglove.SceneUpdate",
    "/scene/robot": "foxglove.SceneUpdate",
    "/scene/fcp": "foxglove.SceneUpdate",
    "/scene/commands": "foxglove.SceneUpdate",
    "/foot_rings": "foxglove.PointCloud",
    "/tf": "foxglove.FrameTransforms",
    "/ee/pose": "foxglove.PoseInFrame",
    "/ee/goal": "foxglove.PoseInFrame",
    "/joint_states": "foxglove.JointStates",
    "/metrics": "tawbc.Metrics",
}


@pytest.fixture(scope="module")
def logged(tmp_path_factory):
    root = tmp_path_factory.mktemp("mcap") / "ds"
    collect(CollectConfig(driver="wbc", **SMALL_RUN), root, episodes=2, mcap=True, progress=False)
    return root


def _read(path):
    from mcap.reader import make_reader
    from mcap_protobuf.decoder import DecoderFactory

    factory, decoders = DecoderFactory(), {}
    with open(path, "rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        schemas = {ch.topic: summary.schemas[ch.schema_id].name for ch in summary.channels.values()}
        messages: dict[str, list] = {}
        for schema, channel, message in reader.iter_messages():
            if channel.message_encoding == "json":
                value = json.loads(message.data)
            else:
                if channel.id not in decoders:
                    decoders[channel.id] = factory.decoder_for(channel.message_encoding, schema)
                value = decoders[channel.id](message.data)
            messages.setdefault(channel.topic, []).append((message.log_time, value))
    return schemas, messages


def test_each_episode_has_a_log_with_foxglove_schemas_and_one_message_per_frame(logged):
    frames = load(logged)
    for ep, n in enumerate(frames.episode_length):
        schemas, messages = _read(mcap_path(logged, ep))
        assert schemas == SCHEMAS
        for topic, msgs in messages.items():
            assert len(msgs) == (1 if topic == "/scene/terrain" else n), topic
        times = [t for t, _ in messages["/tf"]]
        assert times == [round(i * 1e9 / F.FPS) for i in range(n)]
    assert not list((logged / "mcap").glob(".*"))  # no temporary file left


def test_logged_values_equal_the_dataset(logged):
    fr = load(logged)
    ep, s, n = 1, fr.episode_start[1], fr.episode_length[1]
    _, msgs = _read(mcap_path(logged, ep))
    base = fr[F.BASE_POSE][s : s + n]
    tf = [{t.child_frame_id: t for t in m.transforms} for _, m in msgs["/tf"]]
    got = np.array([[b["base"].translation.x, b["base"].translation.y, b["base"].translation.z] for b in tf])
    np.testing.assert_allclose(got, base[:, :3], atol=1e-6)
    q = np.array([[b["base"].rotation.x, b["base"].rotation.y, b["base"].rotation.z, b["base"].rotation.w] for b in tf])
    np.testing.assert_allclose(q, quat_xyzw(base[:, 3:]), atol=1e-6)
    goal = np.array([[m.pose.position.x, m.pose.position.y, m.pose.position.z] for _, m in msgs["/ee/goal"]])
    np.testing.assert_allclose(goal, fr[F.EE_GOAL_WORLD][s : s + n, :3], atol=1e-6)
    e_eep = np.array([m["E_eep"] for _, m in msgs["/metrics"]])
    want = np.linalg.norm(fr[F.EE_POSE][s : s + n, :3] - fr[F.EE_GOAL_WORLD][s : s + n, :3], axis=1)
    np.testing.assert_allclose(e_eep, want, atol=1e-6)
    assert [m["gate"] for _, m in msgs["/metrics"]] == fr[F.GATE][s : s + n].tolist()
    q_joint = np.array([[j.position for j in m.joints] for _, m in msgs["/joint_states"]])
    np.testing.assert_allclose(q_joint, fr[F.OBS_STATE][s : s + n, 5:23], atol=1e-6)
    # the point cloud holds the foot-ring samples in the world
    t = n // 2
    cloud = msgs["/foot_rings"][t][1]
    xyz = np.frombuffer(cloud.data, dtype=[("xyz", "<f4", 3), ("rgba", "u1", 4)])["xyz"]
    yaw = yaw_from_quat(base[t : t + 1, 3:])
    feet = fr[F.FOOT_POS][s + t].reshape(1, 4, 3)
    want = extero_points(fr[F.OBS_EXTERO][s + t][None], feet, base[t : t + 1, :3], yaw, True).reshape(-1, 3)
    np.testing.assert_allclose(xyz, want, atol=1e-5)
    # the robot: 30 primitives per frame, the trunk box at the base position
    robot = msgs["/scene/robot"][t][1].entities[0]
    assert len(robot.cubes) + len(robot.spheres) + len(robot.cylinders) == 30
    trunk = robot.cubes[0].pose.position
    np.testing.assert_allclose([trunk.x, trunk.y, trunk.z], base[t, :3], atol=0.05)
