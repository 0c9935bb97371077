"""examples/abort_sweep_coverage.py against the live server: it flies its sweep through the Python
client and writes a real PNG chart."""
import json
import pathlib
import subprocess

ROOT = pathlib.Path(__file__).resolve().parents[2]
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def test_the_abort_sweep_coverage_example_plots_the_sweep(server, tmp_path):
    out = tmp_path / "coverage.png"
    done = subprocess.run(
        ["/usr/bin/python3", str(ROOT / "examples" / "abort_sweep_coverage.py"), str(out),
         "--url", server.url, "--scenario", "abort-auto", "--from", "20", "--to", "40",
         "--step", "10"], capture_output=True, text=True, timeout=180)
    assert done.returncode == 0, done.stderr
    summary = json.loads(done.stdout)
    sweep = server.get("/api/sweeps/1").json()
    assert sweep["status"] == "completed" and sweep["label"] == "coverage"
    assert summary == sweep["summary"] and summary["cases"] == 3
    data = out.read_bytes()
    assert data[:8] == PNG_MAGIC and data[12:16] == b"IHDR"
    width, height = int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")
    assert (width, height) == (1100, 605)  # 10 x 5.5 in at 110 dpi
    assert len(data) > 20_000  # a chart drawn, not an empty canvas


def test_the_example_names_the_server_s_problem_and_fails(server, tmp_path):
    out = tmp_path / "none.png"
    done = subprocess.run(
        ["/usr/bin/python3", str(ROOT / "examples" / "abort_sweep_coverage.py"), str(out),
         "--url", server.url, "--scenario", "abort-auto", "--from", "40", "--to", "20"],
        capture_output=True, text=True, timeout=60)
    assert done.returncode != 0 and "/to_s" in done.stderr and not out.exists()
