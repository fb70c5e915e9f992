"""write_rosbag: the bag read back by rosbags and by the independent mcap + mcap_ros2 reader."""

from __future__ import annotations

import math
import subprocess
import sys
from collections import Counter, defaultdict
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from rosbags.interfaces import QosDurability, QosReliability
from rosbags.rosbag2 import Reader
from rosbags.typesys import Stores, get_typestore

from clearnav.errors import ClearnavError, ParameterError
from clearnav.grid import OccupancyGrid
from clearnav.record import JOINT_NAMES, ROSBAG2_VERSION, TOPICS, write_rosbag
from clearnav.sim.trace import SimTrace

DT_S = 0.05  # 20 Hz
N = 61  # 3 s, both ends included
V_MPS = 0.3
OMEGA_RADPS = 0.4
X0_M, Y0_M, YAW0_RAD = 0.2, 0.3, 0.5
START_NS = 1_700_000_000_123_456_789
WHEEL_SEP_M = 0.16
WHEEL_R_M = 0.033
K = 37  # the step whose decoded messages are compared with the trace

PER_STEP = ("/odom", "/tf", "/cmd_vel", "/joint_states")
ONCE = ("/map", "/tf_static", "/vis_path")


def make_grid() -> OccupancyGrid:
    """40×30 cells at 5 cm, origin (−0.5, −0.25) m, an off-centre block and two unknown cells."""
    occupied = np.zeros((30, 40), dtype=bool)
    occupied[20:25, 30:36] = True  # rows y 20..24, columns x 30..35: upper right only
    unknown = np.zeros_like(occupied)
    unknown[0, 0] = unknown[1, 0] = True
    return OccupancyGrid(
        occupied, resolution_m=0.05, origin_x_m=-0.5, origin_y_m=-0.25, unknown=unknown
    )


def make_trace() -> SimTrace:
    """An arc at constant v, ω from rest: exact poses, velocity 0 at k = 0."""
    t = (np.arange(N) * DT_S).astype(np.float64)
    yaw = (YAW0_RAD + OMEGA_RADPS * t).astype(np.float64)
    radius = V_MPS / OMEGA_RADPS
    x = X0_M + radius * (np.sin(yaw) - math.sin(YAW0_RAD))
    y = Y0_M - radius * (np.cos(yaw) - math.cos(YAW0_RAD))
    v = np.full(N, V_MPS)
    omega = np.full(N, OMEGA_RADPS)
    v[0] = omega[0] = 0.0
    cmd_v = np.full(N, V_MPS)
    cmd_omega = np.full(N, OMEGA_RADPS)
    cmd_v[-1] = cmd_omega[-1] = 0.0
    path = np.array([[0.2, 0.3], [0.6, 0.3], [0.6, 0.3], [0.6, 0.9], [0.0, 0.9]])
    return SimTrace(
        t_s=t,
        x_m=x,
        y_m=y,
        yaw_rad=yaw,
        v_mps=v,
        omega_radps=omega,
        cmd_v_mps=cmd_v,
        cmd_omega_radps=cmd_omega,
        contact=np.zeros(N, dtype=bool),
        lookahead_m=np.full((N, 2), np.nan),
        path_world_m=path,
        dt_s=DT_S,
    )


def stamp_ns(t_s: float) -> int:
    return START_NS + round(t_s * 1e9)


def yaw_of(q: Any) -> float:
    return 2.0 * math.atan2(q.z, q.w)


@pytest.fixture(scope="module")
def bag(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("bags") / "run"
    written = write_rosbag(
        out,
        make_grid(),
        make_trace(),
        wheel_separation_m=WHEEL_SEP_M,
        wheel_radius_m=WHEEL_R_M,
        start_time_ns=START_NS,
    )
    assert written == out
    return out


@pytest.fixture(scope="module")
def rosbags_messages(bag: Path) -> dict[str, list[tuple[int, Any]]]:
    """Topic → [(bag time ns, message)], deserialised with the Humble typestore."""
    typestore = get_typestore(Stores.ROS2_HUMBLE)
    out: dict[str, list[tuple[int, Any]]] = defaultdict(list)
    with Reader(bag) as reader:
        for conn, t_ns, raw in reader.messages():
            out[conn.topic].append((t_ns, typestore.deserialize_cdr(raw, conn.msgtype)))
    return out


@pytest.fixture(scope="module")
def mcap_messages(bag: Path) -> dict[str, list[tuple[int, Any]]]:
    """Topic → [(log time ns, message)], decoded by mcap_ros2 from the schemas in the file."""
    out: dict[str, list[tuple[int, Any]]] = defaultdict(list)
    with (bag / f"{bag.name}.mcap").open("rb") as fh:
        reader = make_reader(fh, decoder_factories=[DecoderFactory()])
        for _, channel, message, decoded in reader.iter_decoded_messages():
            out[channel.topic].append((message.log_time, decoded))
    return out


# -- layout and metadata -------------------------------------------------------


def test_folder_holds_metadata_naming_mcap_storage(bag: Path) -> None:
    assert sorted(p.name for p in bag.iterdir()) == ["metadata.yaml", "run.mcap"]
    info = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert info["storage_identifier"] == "mcap"
    assert info["version"] == ROSBAG2_VERSION == 8
    assert info["relative_file_paths"] == ["run.mcap"]
    assert info["starting_time"]["nanoseconds_since_epoch"] == START_NS
    assert info["duration"]["nanoseconds"] == stamp_ns((N - 1) * DT_S) - START_NS
    assert info["message_count"] == len(ONCE) + len(PER_STEP) * N
    assert float(info["custom_data"]["clearnav.wheel_radius_m"]) == WHEEL_R_M


def test_metadata_qos_is_a_humble_yaml_string(bag: Path) -> None:
    """Humble reads offered_qos_profiles as a string of YAML with integer enum values."""
    info = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    topics = {t["topic_metadata"]["name"]: t for t in info["topics_with_message_count"]}
    assert set(topics) == set(TOPICS)
    for name, entry in topics.items():
        meta = entry["topic_metadata"]
        assert meta["type"] == TOPICS[name]
        assert meta["serialization_format"] == "cdr"
        assert isinstance(meta["offered_qos_profiles"], str)
        (profile,) = yaml.safe_load(meta["offered_qos_profiles"])
        latched = name in ("/map", "/tf_static")
        assert profile["reliability"] == 1  # RELIABLE
        assert profile["durability"] == (1 if latched else 2)  # TRANSIENT_LOCAL : VOLATILE
        assert profile["deadline"] == {"sec": 9223372036, "nsec": 854775807}
        assert entry["message_count"] == (1 if name in ONCE else N)


def test_rosbags_reader_sees_topics_types_counts_and_latched_qos(bag: Path) -> None:
    with Reader(bag) as reader:
        conns = {c.topic: c for c in reader.connections}
        assert {t: c.msgtype for t, c in conns.items()} == TOPICS
        assert {t: c.msgcount for t, c in conns.items()} == {
            t: 1 if t in ONCE else N for t in TOPICS
        }
        for topic in ("/map", "/tf_static"):
            (qos,) = conns[topic].ext.offered_qos_profiles  # type: ignore[union-attr]
            assert qos.durability == QosDurability.TRANSIENT_LOCAL
            assert qos.reliability == QosReliability.RELIABLE
            assert qos.depth == 1
        (qos,) = conns["/odom"].ext.offered_qos_profiles  # type: ignore[union-attr]
        assert qos.durability == QosDurability.VOLATILE


def test_mcap_file_channels_schemas_and_qos_metadata(bag: Path) -> None:
    with (bag / "run.mcap").open("rb") as fh:
        summary = make_reader(fh).get_summary()
    assert summary is not None
    channels = {c.topic: c for c in summary.channels.values()}
    assert set(channels) == set(TOPICS)
    for topic, channel in channels.items():
        schema = summary.schemas[channel.schema_id]
        assert (schema.name, schema.encoding) == (TOPICS[topic], "ros2msg")
        assert channel.message_encoding == "cdr"
        (profile,) = yaml.safe_load(channel.metadata["offered_qos_profiles"])
        assert profile["durability"] == (1 if topic in ("/map", "/tf_static") else 2)
    counts = summary.statistics.channel_message_counts  # type: ignore[union-attr]
    assert dict(counts) == {c.id: 1 if t in ONCE else N for t, c in channels.items()}


# -- content, through both readers ----------------------------------------------

READERS = ("rosbags_messages", "mcap_messages")


@pytest.mark.parametrize("source", READERS)
def test_counts_and_stamps_are_the_sim_times(source: str, request: pytest.FixtureRequest) -> None:
    msgs: dict[str, list[tuple[int, Any]]] = request.getfixturevalue(source)
    assert Counter({t: len(m) for t, m in msgs.items()}) == Counter(
        {t: 1 if t in ONCE else N for t in TOPICS}
    )
    expected = [stamp_ns(k * DT_S) for k in range(N)]
    for topic in ("/odom", "/joint_states"):
        assert [t for t, _ in msgs[topic]] == expected
        assert [m.header.stamp.sec * 10**9 + m.header.stamp.nanosec for _, m in msgs[topic]] == (
            expected
        )
    assert [t for t, _ in msgs["/cmd_vel"]] == expected
    tf_stamps = [m.transforms[0].header.stamp for _, m in msgs["/tf"]]
    assert [s.sec * 10**9 + s.nanosec for s in tf_stamps] == expected
    for topic in ONCE:
        assert msgs[topic][0][0] == START_NS


@pytest.mark.parametrize("source", READERS)
def test_odom_and_tf_equal_the_trace(source: str, request: pytest.FixtureRequest) -> None:
    msgs: dict[str, list[tuple[int, Any]]] = request.getfixturevalue(source)
    trace = make_trace()
    odom = msgs["/odom"][K][1]
    assert (odom.header.frame_id, odom.child_frame_id) == ("odom", "base_footprint")
    pose = odom.pose.pose
    assert pose.position.x == pytest.approx(trace.x_m[K], abs=1e-12)
    assert pose.position.y == pytest.approx(trace.y_m[K], abs=1e-12)
    assert pose.position.z == 0.0
    assert (pose.orientation.x, pose.orientation.y) == (0.0, 0.0)
    assert yaw_of(pose.orientation) == pytest.approx(trace.yaw_rad[K], abs=1e-12)
    assert odom.twist.twist.linear.x == V_MPS
    assert odom.twist.twist.angular.z == OMEGA_RADPS

    (tf,) = msgs["/tf"][K][1].transforms
    assert (tf.header.frame_id, tf.child_frame_id) == ("odom", "base_footprint")
    assert tf.transform.translation.x == pose.position.x
    assert tf.transform.translation.y == pose.position.y
    assert tf.transform.rotation.z == pose.orientation.z
    assert tf.transform.rotation.w == pose.orientation.w

    cmd_first, cmd_last = msgs["/cmd_vel"][0][1], msgs["/cmd_vel"][-1][1]
    assert (cmd_first.linear.x, cmd_first.angular.z) == (V_MPS, OMEGA_RADPS)
    assert (cmd_last.linear.x, cmd_last.angular.z) == (0.0, 0.0)


@pytest.mark.parametrize("source", READERS)
def test_map_equals_the_grid_row_y0_first(source: str, request: pytest.FixtureRequest) -> None:
    msgs: dict[str, list[tuple[int, Any]]] = request.getfixturevalue(source)
    grid = make_grid()
    ((_, msg),) = msgs["/map"]
    assert msg.header.frame_id == "map"
    info = msg.info
    assert (info.width, info.height) == (40, 30)
    assert info.resolution == pytest.approx(0.05, rel=1e-7)  # float32 in the message
    assert (info.origin.position.x, info.origin.position.y) == (-0.5, -0.25)
    assert info.origin.orientation.w == 1.0
    data = np.asarray(msg.data, dtype=np.int8)
    np.testing.assert_array_equal(data, grid.to_ros_values().reshape(-1))
    values = data.reshape(30, 40)  # row-major from cell (0, 0)
    assert values[21, 31] == 100 and values[30 - 1 - 21, 31] == 0  # not flipped
    assert values[0, 0] == values[1, 0] == -1 and values[0, 1] == 0
    assert int((values == 100).sum()) == 5 * 6


@pytest.mark.parametrize("source", READERS)
def test_tf_static_is_map_to_odom_identity(source: str, request: pytest.FixtureRequest) -> None:
    msgs: dict[str, list[tuple[int, Any]]] = request.getfixturevalue(source)
    ((_, msg),) = msgs["/tf_static"]
    (tf,) = msg.transforms
    assert (tf.header.frame_id, tf.child_frame_id) == ("map", "odom")
    t, r = tf.transform.translation, tf.transform.rotation
    assert (t.x, t.y, t.z, r.x, r.y, r.z, r.w) == (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0)


@pytest.mark.parametrize("source", READERS)
def test_path_faces_along_each_segment(source: str, request: pytest.FixtureRequest) -> None:
    msgs: dict[str, list[tuple[int, Any]]] = request.getfixturevalue(source)
    ((_, msg),) = msgs["/vis_path"]
    assert msg.header.frame_id == "map"
    points = [(p.pose.position.x, p.pose.position.y) for p in msg.poses]
    np.testing.assert_array_equal(points, make_trace().path_world_m)
    assert all(p.header.frame_id == "map" for p in msg.poses)
    yaws = [yaw_of(p.pose.orientation) for p in msg.poses]
    # east, (repeated point keeps) east, north, west, last keeps west
    np.testing.assert_allclose(yaws, [0.0, 0.0, math.pi / 2, math.pi, math.pi], atol=1e-12)


@pytest.mark.parametrize("source", READERS)
def test_joint_states_follow_the_wheel_kinematics(
    source: str, request: pytest.FixtureRequest
) -> None:
    msgs: dict[str, list[tuple[int, Any]]] = request.getfixturevalue(source)
    states = [m for _, m in msgs["/joint_states"]]
    assert all(list(m.name) == list(JOINT_NAMES) for m in states)
    assert list(JOINT_NAMES) == ["wheel_left_joint", "wheel_right_joint"]
    pos = np.array([m.position for m in states])
    vel = np.array([m.velocity for m in states])
    half = 0.5 * WHEEL_SEP_M * OMEGA_RADPS
    np.testing.assert_allclose(vel[0], [0.0, 0.0])
    np.testing.assert_allclose(
        vel[1:], [[(V_MPS - half) / WHEEL_R_M, (V_MPS + half) / WHEEL_R_M]] * (N - 1)
    )
    np.testing.assert_allclose(pos[0], [0.0, 0.0])
    # Independent of the writer's formula: rolled distance = arc length, wheel difference = turn.
    trace = make_trace()
    travelled = WHEEL_R_M * pos.mean(axis=1)
    turned = WHEEL_R_M * (pos[:, 1] - pos[:, 0]) / WHEEL_SEP_M
    np.testing.assert_allclose(travelled, V_MPS * trace.t_s, atol=1e-12)
    np.testing.assert_allclose(turned, trace.yaw_rad - YAW0_RAD, atol=1e-12)
    assert all(len(m.effort) == 0 for m in states)


# -- validation ----------------------------------------------------------------


def test_existing_folder_is_refused_unless_overwrite(tmp_path: Path) -> None:
    grid, trace = make_grid(), make_trace()
    out = write_rosbag(tmp_path / "bag", grid, trace)
    with pytest.raises(ParameterError, match=r"exists already.*overwrite=True"):
        write_rosbag(out, grid, trace)
    write_rosbag(out, grid, trace, overwrite=True, start_time_ns=5)
    with Reader(out) as reader:
        assert reader.start_time == 5


def test_overwrite_never_deletes_a_folder_that_is_not_a_bag(tmp_path: Path) -> None:
    precious = tmp_path / "thesis"
    precious.mkdir()
    (precious / "chapter1.tex").write_text("keep me")
    with pytest.raises(ParameterError, match="does not look like a bag"):
        write_rosbag(precious, make_grid(), make_trace(), overwrite=True)
    assert (precious / "chapter1.tex").read_text() == "keep me"
    (tmp_path / "file").write_text("x")
    with pytest.raises(ParameterError, match="not a folder"):
        write_rosbag(tmp_path / "file", make_grid(), make_trace(), overwrite=True)


def test_missing_parent_folder_is_a_clear_error(tmp_path: Path) -> None:
    with pytest.raises(ParameterError, match=r"parent folder .* does not exist"):
        write_rosbag(tmp_path / "no" / "such" / "bag", make_grid(), make_trace())


def _with(trace: SimTrace, **changes: Any) -> SimTrace:
    fields = {name: getattr(trace, name) for name in trace.__dataclass_fields__}
    fields.update(changes)
    return SimTrace(**fields)


def test_empty_trace_is_refused(tmp_path: Path) -> None:
    empty = np.zeros(0)
    trace = SimTrace(
        t_s=empty, x_m=empty, y_m=empty, yaw_rad=empty, v_mps=empty, omega_radps=empty,
        cmd_v_mps=empty, cmd_omega_radps=empty, contact=np.zeros(0, bool),
        lookahead_m=np.zeros((0, 2)), path_world_m=np.zeros((0, 2)), dt_s=0.05,
    )  # fmt: skip
    with pytest.raises(ParameterError, match="at least one step"):
        write_rosbag(tmp_path / "bag", make_grid(), trace)
    assert not (tmp_path / "bag").exists()


@pytest.mark.parametrize(
    ("changes", "fragment"),
    [
        ({"x_m": np.full(N, np.nan)}, "trace.x_m must be finite"),
        ({"t_s": np.zeros(N)}, "t_s must strictly increase"),
        ({"t_s": np.arange(N) * DT_S - 1.0}, "t_s must be >= 0"),
    ],
)
def test_bad_trace_is_refused(tmp_path: Path, changes: dict[str, Any], fragment: str) -> None:
    with pytest.raises(ParameterError, match=fragment):
        write_rosbag(tmp_path / "bag", make_grid(), _with(make_trace(), **changes))
    assert not (tmp_path / "bag").exists()


@pytest.mark.parametrize(
    ("kwargs", "fragment"),
    [
        ({"wheel_radius_m": 0.0}, "wheel_radius_m must be > 0"),
        ({"wheel_separation_m": math.nan}, "wheel_separation_m must be a finite"),
        ({"robot_radius_m": -1.0}, "robot_radius_m must be > 0"),
        ({"frame_odom": "map"}, "must be distinct"),
        ({"frame_base": ""}, "frame_base must be a non-empty string"),
        ({"start_time_ns": -1}, "start_time_ns must be >= 0"),
        ({"start_time_ns": 1.5}, "start_time_ns must be an integer"),
    ],
)
def test_bad_parameters_are_refused(tmp_path: Path, kwargs: dict[str, Any], fragment: str) -> None:
    with pytest.raises(ClearnavError, match=fragment):
        write_rosbag(tmp_path / "bag", make_grid(), make_trace(), **kwargs)
    assert not (tmp_path / "bag").exists()


def test_frames_are_configurable(tmp_path: Path) -> None:
    out = write_rosbag(
        tmp_path / "bag", make_grid(), make_trace(), frame_map="world", frame_odom="odom_sim",
        frame_base="base_link",
    )  # fmt: skip
    typestore = get_typestore(Stores.ROS2_HUMBLE)
    with Reader(out) as reader:
        seen = {}
        for conn, _, raw in reader.messages():
            if conn.topic in ("/tf_static", "/tf") and conn.topic not in seen:
                (tf,) = typestore.deserialize_cdr(raw, conn.msgtype).transforms  # type: ignore[attr-defined]
                seen[conn.topic] = (tf.header.frame_id, tf.child_frame_id)
    assert seen == {"/tf_static": ("world", "odom_sim"), "/tf": ("odom_sim", "base_link")}


def test_import_guard_names_the_extra() -> None:
    code = (
        "import sys\n"
        "sys.modules['rosbags'] = None\n"
        "try:\n"
        "    import clearnav.record\n"
        "except ImportError as exc:\n"
        "    print(exc)\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=120
    ).stdout
    assert "clearnav[ros]" in out
