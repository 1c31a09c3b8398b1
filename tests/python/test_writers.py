"""The Python writers (write_obj, Pattern.write_dxf / write_svg) write atomically: a failure
part way keeps the old file byte for byte and leaves no temporary; a success replaces the
file (a new inode) instead of rewriting it; devices are written in place."""

from __future__ import annotations

import errno
import os
import stat

import numpy as np
import pytest

import weft
from weft.export import write_file
from conftest import grid


def piece():
    pos, tri = grid(4, 3)
    uv = pos[:, :2].copy()
    return pos, tri, uv, weft.Pattern.from_flattening(tri, uv)


def writers():
    pos, tri, uv, pat = piece()
    return {
        "obj": lambda p: weft.write_obj(p, pos, tri, uv),
        "dxf": pat.write_dxf,
        "svg": pat.write_svg,
    }


def test_failed_write_keeps_the_old_file_and_removes_the_temporary(tmp_path):
    path = tmp_path / "out.obj"
    old = bytes(range(256)) * 20
    path.write_bytes(old)

    def chunks():
        for i in range(20000):  # past any buffer: bytes reach the temporary
            yield f"v {i} {i} {i}\n"
        raise OSError(errno.ENOSPC, "No space left on device (simulated)")

    with pytest.raises(OSError, match="No space left"):
        write_file(path, chunks())
    assert path.read_bytes() == old
    assert sorted(os.listdir(tmp_path)) == ["out.obj"]


@pytest.mark.parametrize("kind", ["obj", "dxf", "svg"])
def test_full_disk_at_fsync_keeps_the_old_file(tmp_path, monkeypatch, kind):
    path = tmp_path / f"out.{kind}"
    path.write_text("old\n")

    def no_space(fd):
        raise OSError(errno.ENOSPC, "No space left on device (simulated)")

    monkeypatch.setattr(os, "fsync", no_space)
    with pytest.raises(OSError, match="No space left"):
        writers()[kind](path)
    assert path.read_text() == "old\n"
    assert sorted(os.listdir(tmp_path)) == [f"out.{kind}"]


@pytest.mark.parametrize("kind", ["obj", "dxf", "svg"])
def test_success_replaces_the_file_and_keeps_its_mode(tmp_path, kind):
    path = tmp_path / f"out.{kind}"
    path.write_text("old\n")
    os.chmod(path, 0o640)
    keep = tmp_path / "hard_link"
    os.link(path, keep)
    inode = os.stat(path).st_ino
    writers()[kind](path)
    assert os.stat(path).st_ino != inode
    assert keep.read_text() == "old\n"
    assert stat.S_IMODE(os.stat(path).st_mode) == 0o640
    assert len(path.read_bytes()) > 100
    assert b"\r\n" not in path.read_bytes()
    assert sorted(os.listdir(tmp_path)) == ["hard_link", f"out.{kind}"]


def test_links_stay_links_and_devices_stay_devices(tmp_path):
    pos, tri, uv, _ = piece()
    (tmp_path / "real.obj").write_text("old\n")
    link = tmp_path / "link.obj"
    os.symlink("real.obj", link)
    weft.write_obj(link, pos, tri, uv)
    assert link.is_symlink()
    assert np.array_equal(weft.read_obj_uv(tmp_path / "real.obj")[1], uv)
    if os.path.exists("/dev/null"):
        weft.write_obj("/dev/null", pos, tri, uv)
        assert stat.S_ISCHR(os.stat("/dev/null").st_mode)
