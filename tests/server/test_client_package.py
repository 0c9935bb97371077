"""clients/python builds as the `lass-client` package pip installs: its modules, its version and
its three dependencies (offline: no index, the interpreter's own setuptools)."""
import pathlib
import shutil
import subprocess
import zipfile

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
PY = "/usr/bin/python3"


def pip(*args, cwd):
    return subprocess.run([PY, "-m", "pip", *args], capture_output=True, text=True, cwd=cwd,
                          timeout=120)


def test_pip_builds_and_installs_the_client(tmp_path):
    if pip("--version", cwd=tmp_path).returncode != 0:
        pytest.skip("no pip for /usr/bin/python3")
    src = tmp_path / "src"  # a copy: a build writes build/ and egg-info next to pyproject.toml
    shutil.copytree(ROOT / "clients" / "python", src,
                    ignore=shutil.ignore_patterns("build", "*.egg-info", "__pycache__"))
    r = pip("wheel", "-q", "--no-deps", "--no-build-isolation", "--no-index", "-w",
            str(tmp_path / "dist"), str(src), cwd=tmp_path)
    assert r.returncode == 0, r.stdout + r.stderr
    (wheel,) = (tmp_path / "dist").glob("lass_client-*.whl")
    names = zipfile.ZipFile(wheel).namelist()
    modules = sorted(p.name for p in (ROOT / "clients" / "python" / "lass_client").glob("*.py"))
    assert sorted(n.split("/")[1] for n in names if n.startswith("lass_client/")) == modules
    meta = next(zipfile.ZipFile(wheel).read(n).decode() for n in names if n.endswith("METADATA"))
    assert "Name: lass-client" in meta
    requires = {line.split()[1] for line in meta.splitlines() if line.startswith("Requires-Dist:")}
    assert requires == {"requests", "pandas", "websockets"}
    r = pip("install", "-q", "--no-deps", "--no-index", "--target", str(tmp_path / "site"),
            str(wheel), cwd=tmp_path)
    assert r.returncode == 0, r.stdout + r.stderr
    r = subprocess.run([PY, "-c", "import lass_client; print(lass_client.__file__, "
                        "lass_client.__version__)"], capture_output=True, text=True,
                       cwd=tmp_path, env={"PYTHONPATH": str(tmp_path / "site")}, timeout=60)
    assert r.returncode == 0, r.stderr
    path, version = r.stdout.split()
    assert path.startswith(str(tmp_path / "site")) and f"Version: {version}" in meta
