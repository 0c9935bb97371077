"""The Debian package (cmake/packaging.cmake, docs/operations.md): `cpack -G DEB` of the build
folder makes lass_<version>_amd64.deb with the binary, the dashboard, the data, the unit and
/etc/default/lass (a conffile), Depends from the shared libraries; unpacked into a scratch root
(`dpkg -x`: files only, no maintainer scripts, no dpkg database touched), its lass serves the
dashboard and flies the nominal launch from the installed layout, with the source tree hidden."""
import os
import pathlib
import re
import shutil
import subprocess
import time

import pytest
import requests

BUILD = pathlib.Path(os.environ.get("LASS_BUILD_DIR", pathlib.Path(__file__).parents[2] / "build"))
SOURCE = pathlib.Path(__file__).resolve().parents[2]
VERSION = re.search(r"project\(LASS VERSION ([\d.]+)",
                    (SOURCE / "CMakeLists.txt").read_text()).group(1)


def sh(*args, **kw):
    return subprocess.run(args, capture_output=True, text=True, check=True, **kw).stdout


@pytest.fixture(scope="module")
def deb(tmp_path_factory):
    if not (SOURCE / "web" / "dist" / "app.js").exists():
        pytest.skip("no dashboard bundle (web/dist): the package would lack it")
    out = tmp_path_factory.mktemp("deb")
    # Into a scratch folder (-B): the build folder gets no package and stays as it was.
    sh("cpack", "-G", "DEB", "--config", str(BUILD / "CPackConfig.cmake"), "-B", str(out))
    debs = list(out.glob("*.deb"))
    assert [d.name for d in debs] == [f"lass_{VERSION}_amd64.deb"]
    return debs[0]


def test_package_holds_binary_unit_dashboard_data_and_conffile(deb):
    listing = sh("dpkg-deb", "-c", str(deb))
    files = {line.split()[-1].lstrip(".") for line in listing.splitlines()}
    modes = {line.split()[-1].lstrip("."): line.split()[0] for line in listing.splitlines()}
    for f in ["/usr/bin/lass", "/lib/systemd/system/lass.service", "/etc/default/lass",
              "/usr/share/lass/web/index.html", "/usr/share/lass/web/dist/app.js",
              "/usr/share/lass/web/dist/app.css",
              "/usr/share/lass/data/vehicles/lass-161c.json",
              "/usr/share/lass/data/sites/landing-sites.json"]:
        assert f in files, f
    assert modes["/usr/bin/lass"] == "-rwxr-xr-x"
    assert modes["/etc/default/lass"] == "-rw-------"  # it may hold the token
    assert not [f for f in files if "/web/src" in f or "node_modules" in f or "/tests" in f]

    info = sh("dpkg-deb", "-I", str(deb))
    fields = dict(re.findall(r"^ (\w[\w-]*): (.*)$", info, re.M))
    assert fields["Package"] == "lass" and fields["Version"] == VERSION
    assert fields["Architecture"] == "amd64" and fields["Maintainer"]
    depends = [d.strip().split()[0] for d in fields["Depends"].split(",")]
    assert "libc6" in depends and "libsqlite3-0" in depends and "adduser" in depends, depends

    control = deb.parent / "control"
    sh("dpkg-deb", "-e", str(deb), str(control))
    assert (control / "conffiles").read_text().split() == ["/etc/default/lass"]
    for script in ["postinst", "prerm", "postrm"]:
        assert os.access(control / script, os.X_OK), script
        sh("sh", "-n", str(control / script))
    assert "adduser --system" in (control / "postinst").read_text()


def test_unit_runs_the_service_as_its_user_hardened(deb, tmp_path):
    root = tmp_path / "root"
    sh("dpkg-deb", "-x", str(deb), str(root))
    unit = (root / "lib/systemd/system/lass.service").read_text()
    settings = re.findall(r"^(\w+)=(.*)$", unit, re.M)
    keys = dict(settings)
    assert keys["User"] == "lass" and keys["StateDirectory"] == "lass"
    assert keys["ExecStart"].startswith("/usr/bin/lass serve --db /var/lib/lass/lass.db ")
    assert "--token" not in keys["ExecStart"]  # LASS_TOKEN through the environment
    assert keys["EnvironmentFile"] == "-/etc/default/lass"
    assert keys["KillSignal"] == "SIGTERM" and "ExecReload" not in keys  # the server has none
    for k in ["NoNewPrivileges", "ProtectHome", "PrivateTmp", "PrivateDevices",
              "ProtectKernelTunables", "ProtectKernelModules"]:
        assert keys[k] == "yes", k
    assert keys["ProtectSystem"] == "strict" and keys["CapabilityBoundingSet"] == ""
    assert keys["RestrictAddressFamilies"] == "AF_INET AF_INET6 AF_UNIX"
    # /etc/default/lass sets what ExecStart uses; the token stays commented out.
    default = (root / "etc/default/lass").read_text()
    for var in ["LASS_HOST", "LASS_PORT", "LASS_WORKERS", "LASS_LOG_LEVEL"]:
        assert re.search(rf"^{var}=\S+$", default, re.M), var
        assert "${" + var + "}" in keys["ExecStart"], var
    assert re.search(r"^#LASS_TOKEN=", default, re.M)
    # systemd's own check of the unit (keys, values, the ExecStart binary: pointed at the
    # unpacked one, as /usr/bin/lass is not installed here); skipped where it cannot run.
    if not shutil.which("systemd-analyze"):
        pytest.skip("no systemd-analyze")
    (tmp_path / "unit").mkdir()
    copy = tmp_path / "unit" / "lass.service"
    copy.write_text(unit.replace("/usr/bin/lass", str(root / "usr/bin/lass")))
    r = subprocess.run(["systemd-analyze", "verify", str(copy)], capture_output=True, text=True)
    if r.returncode != 0 and "lass.service:" not in r.stderr:
        pytest.skip(f"systemd-analyze verify cannot run here: {r.stderr.strip()[:200]}")
    assert r.returncode == 0 and "lass.service" not in r.stderr, r.stderr


def hidden_source_prefix():
    """A command prefix that bind-mounts empty folders over the source tree's data/ and web/ in
    a private mount namespace (root only), so that a binary finds nothing there."""
    if os.geteuid() != 0 or not shutil.which("unshare"):
        return None
    empty = "/tmp/lass-empty"
    os.makedirs(empty, exist_ok=True)
    script = (f"mount --bind {empty} {SOURCE}/data && mount --bind {empty} {SOURCE}/web && "
              'exec "$@"')
    prefix = ["unshare", "--mount", "--propagation", "private", "sh", "-c", script, "sh"]
    if subprocess.run([*prefix, "test", "!", "-e", f"{SOURCE}/data/vehicles"]).returncode != 0:
        return None
    return prefix


def test_installed_lass_serves_the_dashboard_and_flies_from_its_own_layout(deb, tmp_path):
    root = tmp_path / "root"
    sh("dpkg-deb", "-x", str(deb), str(root))
    share = root / "usr/share/lass"
    # A mark only the installed page carries: what / serves comes from share/lass/web.
    index = share / "web/index.html"
    index.write_text(index.read_text().replace("<title>", "<!-- installed copy --><title>"))
    env = {k: v for k, v in os.environ.items()
           if k not in ("LASS_DATA_DIR", "LASS_WEB_DIR", "LASS_TOKEN")}
    prefix = hidden_source_prefix() or []
    exe = str(root / "usr/bin/lass")
    proc = subprocess.Popen([*prefix, exe, "serve", "--port", "0", "--db", str(tmp_path / "t.db"),
                             "--workers", "1"], stdout=subprocess.PIPE,
                            stderr=subprocess.DEVNULL, text=True, env=env, cwd=tmp_path)
    try:
        line = proc.stdout.readline()
        assert line.startswith("listening on http://"), line
        url = line.split()[-1]
        page = requests.get(url + "/", timeout=10)
        assert page.status_code == 200 and "<!-- installed copy -->" in page.text
        assert "/dist/app.js" in page.text
        assert requests.get(url + "/dist/app.js", timeout=10).status_code == 200
        r = requests.post(url + "/api/runs", json={}, timeout=10)
        assert r.status_code == 201, r.text
        rid = r.json()["id"]
        deadline = time.time() + 120
        while (doc := requests.get(f"{url}/api/runs/{rid}", timeout=10).json())["status"] in (
                "queued", "running") and time.time() < deadline:
            time.sleep(0.1)
        assert doc["status"] == "completed", doc
        assert doc["result"]["status"] == "completed"
    finally:
        proc.terminate()
        proc.wait(timeout=30)
    assert proc.returncode == 0
    # The data came from share/lass/data: with it broken there, the installed binary says so.
    (share / "data/vehicles/lass-161c.json").write_text("{}")
    r = subprocess.run([*prefix, exe, "vehicle"], capture_output=True, text=True, env=env)
    assert r.returncode != 0 and str(share / "data/vehicles/lass-161c.json") in r.stderr, r.stderr


def test_postinst_creates_the_system_user_once(deb, tmp_path):
    """postinst configure, with adduser, getent and systemctl stubbed on PATH: the user is
    created when missing, left alone when present; other actions do nothing."""
    sh("dpkg-deb", "-e", str(deb), str(tmp_path / "control"))
    postinst = str(tmp_path / "control" / "postinst")
    stubs = tmp_path / "bin"
    stubs.mkdir()
    calls = tmp_path / "calls"
    for name, status in [("adduser", 0), ("systemctl", 0), ("getent", "${GETENT_STATUS}")]:
        (stubs / name).write_text(f'#!/bin/sh\necho "{name} $*" >> {calls}\nexit {status}\n')
        (stubs / name).chmod(0o755)
    env = {"PATH": f"{stubs}:/usr/bin:/bin"}

    def run(*args, getent_status):
        calls.write_text("")
        subprocess.run(["sh", postinst, *args], env={**env, "GETENT_STATUS": str(getent_status)},
                       check=True)
        return [line for line in calls.read_text().splitlines() if not line.startswith("getent")]

    added = run("configure", "", getent_status=2)  # no such user
    assert any(c.startswith("adduser --system --group --home /var/lib/lass") and
               c.endswith(" lass") for c in added), added
    assert not [c for c in run("configure", "0.1.0", getent_status=0) if c.startswith("adduser")]
    assert not [c for c in run("abort-upgrade", getent_status=2) if c.startswith("adduser")]


def test_dpkg_installs_and_removes_it_cleanly_in_a_scratch_root(deb, tmp_path):
    """A real `dpkg -i`, `-r` and `--purge` into a scratch root with its own dpkg database
    (`--instdir`, `--admindir`): the host's packages are not that database's, so their Depends are
    forced, and the maintainer scripts run outside a chroot (the scratch root has no shell) with
    adduser, getent and systemctl stubbed first on PATH, so the host is not touched."""
    root = tmp_path / "root"
    admin = root / "var/lib/dpkg"
    for d in ("updates", "info"):
        (admin / d).mkdir(parents=True)
    (admin / "status").touch()
    stubs = tmp_path / "stubs"
    stubs.mkdir()
    calls = tmp_path / "calls"
    for name, status in [("adduser", 0), ("systemctl", 0), ("getent", 2)]:
        (stubs / name).write_text(f'#!/bin/sh\necho "{name} $*" >> {calls}\nexit {status}\n')
        (stubs / name).chmod(0o755)
    env = {**os.environ, "PATH": f"{stubs}:{os.environ['PATH']}"}

    def dpkg(*args):
        return subprocess.run(["dpkg", f"--instdir={root}", f"--admindir={admin}",
                               "--force-depends", "--force-script-chrootless", "--force-not-root",
                               *args], capture_output=True, text=True, env=env)

    def state():
        r = subprocess.run(["dpkg-query", f"--admindir={admin}", "-W", "-f=${db:Status-Abbrev}",
                            "lass"], capture_output=True, text=True)
        return r.stdout.strip()

    r = dpkg("-i", str(deb))
    assert r.returncode == 0, r.stderr
    assert state() == "ii"
    assert (root / "usr/bin/lass").is_file() and (root / "lib/systemd/system/lass.service").is_file()
    assert (root / "usr/share/lass/web/dist/app.js").is_file()
    assert "adduser --system" in calls.read_text()  # postinst configure ran, with the stubs
    listed = subprocess.run(["dpkg-query", f"--admindir={admin}", "-L", "lass"],
                            capture_output=True, text=True, check=True).stdout.split()
    assert "/usr/bin/lass" in listed and "/etc/default/lass" in listed
    conffiles = subprocess.run(["dpkg-query", f"--admindir={admin}", "-W", "-f=${Conffiles}",
                                "lass"], capture_output=True, text=True, check=True).stdout
    assert "/etc/default/lass" in conffiles

    r = dpkg("-r", "lass")  # removed: the binary goes, the settings (a conffile) stay
    assert r.returncode == 0, r.stderr
    assert state() == "rc"
    assert not (root / "usr/bin/lass").exists() and (root / "etc/default/lass").exists()
    r = dpkg("--purge", "lass")
    assert r.returncode == 0, r.stderr
    assert not (root / "etc/default/lass").exists() and state() in ("", "un")
