"""tawbc-collect on a local Ray cluster that listens on loopback only; a killed worker costs nothing."""

from __future__ import annotations

import ipaddress
import os
import signal
import threading
import time
from pathlib import Path

import numpy as np
import pytest
from conftest import SMALL_RUN

from tawbc_data.collect import CollectConfig, collect
from tawbc_data.dataset import load


def _listening_inodes() -> dict[str, str]:
    """inode -> local address of every listening TCP socket (IPv4 and IPv6)."""
    out = {}
    for name in ("tcp", "tcp6"):
        for line in Path(f"/proc/net/{name}").read_text().splitlines()[1:]:
            fields = line.split()
            if fields[3] == "0A":  # LISTEN
                out[fields[9]] = fields[1].split(":")[0]
    return out


def _process_sockets(pid: int) -> set[str]:
    inodes = set()
    try:
        for fd in os.listdir(f"/proc/{pid}/fd"):
            target = os.readlink(f"/proc/{pid}/fd/{fd}")
            if target.startswith("socket:["):
                inodes.add(target[8:-1])
    except OSError:
        pass
    return inodes


def _ray_pids() -> list[int]:
    pids = []
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                cmd = Path(f"/proc/{entry}/cmdline").read_bytes().replace(b"\0", b" ")
            except OSError:
                continue
            if b"ray" in cmd and int(entry) != os.getpid():
                pids.append(int(entry))
    return pids


def _is_loopback(hex_addr: str) -> bool:
    """An address as /proc/net/tcp{,6} spells it: 32-bit words in host (little-endian) order."""
    raw = b"".join(bytes.fromhex(hex_addr[i : i + 8])[::-1] for i in range(0, len(hex_addr), 8))
    ip = ipaddress.ip_address(raw)
    if isinstance(ip, ipaddress.IPv6Address) and ip.ipv4_mapped is not None:
        ip = ip.ipv4_mapped
    return ip.is_loopback


@pytest.fixture(scope="module")
def local_ray():
    os.environ["RAY_USAGE_STATS_ENABLED"] = "0"
    os.environ["RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER"] = "0"
    import ray

    ray.init(num_cpus=2, include_dashboard=False, _node_ip_address="127.0.0.1", log_to_driver=False)
    yield ray
    ray.shutdown()


@pytest.mark.slow
def test_ray_listens_on_loopback_only(local_ray):
    assert _is_loopback("0100007F") and _is_loopback("0000000000000000FFFF00000100007F")  # 127.0.0.1, ::ffff:127.0.0.1
    assert not _is_loopback("00000000") and not _is_loopback("0F02000A")  # 0.0.0.0, 10.0.2.15
    assert local_ray.util.get_node_ip_address() == "127.0.0.1"
    listening = _listening_inodes()
    ray_listeners = {ino: addr for pid in _ray_pids() for ino in _process_sockets(pid) if (addr := listening.get(ino))}
    assert ray_listeners, "found no listening socket of the Ray processes"
    outside = {ino: addr for ino, addr in ray_listeners.items() if not _is_loopback(addr)}
    assert not outside, outside


@pytest.mark.slow
def test_ray_collection_survives_a_killed_worker(local_ray, small_dataset, tmp_path):
    killed, done = [], threading.Event()

    def kill_one_running_task():
        # no fixed deadline: on a loaded machine the workers can take a minute to start
        while not done.is_set() and not killed:
            for pid in _ray_pids():
                try:
                    title = Path(f"/proc/{pid}/cmdline").read_bytes()
                except OSError:
                    continue
                if title.startswith(b"ray::run_episode"):
                    time.sleep(0.3)  # well inside the episode
                    os.kill(pid, signal.SIGKILL)
                    killed.append(pid)
                    return
            time.sleep(0.05)

    killer = threading.Thread(target=kill_one_running_task)
    killer.start()
    try:
        collect(CollectConfig(driver="wbc", **SMALL_RUN), tmp_path / "ds", episodes=3, ray_address="", progress=False)
    finally:
        done.set()
        killer.join()
    assert killed, "no Ray worker was seen running an episode"
    got, want = load(tmp_path / "ds"), load(small_dataset)
    assert got.episode_length.tolist() == want.episode_length.tolist()  # no episode lost or duplicated
    for name in want.columns:
        np.testing.assert_array_equal(got[name], want[name], err_msg=name)
