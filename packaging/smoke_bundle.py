"""Smoke test of the built desktop bundle (dist/semirail/, from packaging/build.sh).

    python3 packaging/smoke_bundle.py [BUNDLE] [--out DIR]

Runs the bundle's own program as a fresh user would (an empty home, so no recent projects and empty
caches; a bare environment without PYTHONPATH or the venv on PATH) and checks:

- ``--help`` lists every command family and ``--version`` answers;
- one headless command of each family on small inputs, its JSON read and checked against what it must
  be independently of the code (counts that follow from the inputs, a closed form, a physical bound);
- numba's kernels compile into the per-user cache (never into the bundle) and a second start reuses
  them (no kernel compiled again);
- a 20 s run on the bundled example project;
- the GUI, started on a virtual X screen (Xvfb), opens the bundled example project and draws a window
  that is not blank (the screen is read from Xvfb's frame buffer and kept as gui.png);
- the bundle's files are unchanged afterwards, and the desktop entry is valid.

As root with ``unshare``, every command runs in a mount namespace where the checkout's .venv, core/ and
app/ are hidden, so the bundle cannot lean on them. Uses the Python standard library only, so any
``python3`` runs it. Prints the wall time of each step (the cold and warm start times among them);
exits 1 when a check fails. Physics is the test suite's business; these checks only show that the
frozen program computes what the commands promise.
"""

from __future__ import annotations

import argparse
import array
import functools
import json
import math
import os
import re
import shlex
import shutil
import signal
import struct
import subprocess
import sys
import tempfile
import time
import zlib
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
FAMILIES = ("bench", "contact", "critical-speed", "damper", "quarter-car", "ride-index", "ride-spread",
            "run", "study", "track")
"""Every top-level command of ``semirail --help`` (a family the bundle lost would be missing there)."""


class CheckFailed(Exception):
    pass


def check(condition: bool, message: str) -> None:
    if not condition:
        raise CheckFailed(message)


class Bundle:
    """The bundle's program, run in a fresh home with a bare environment (and the checkout hidden)."""

    def __init__(self, folder: Path, scratch: Path):
        self.folder = folder
        self.program = folder / "semirail"
        self.home = scratch / "home"
        self.work = scratch / "work"
        self.home.mkdir()
        self.work.mkdir()
        self.env = {"HOME": str(self.home), "PATH": "/usr/local/bin:/usr/bin:/bin", "LANG": "C.UTF-8",
                    "TMPDIR": str(scratch)}
        self.hidden = self._hideable()
        self.prefix = self._namespace_prefix() if self.hidden else []

    def _hideable(self) -> list[Path]:
        """The checkout's folders the bundle must not need (those that exist and do not hold it)."""
        paths = [REPO / ".venv", REPO / "core", REPO / "app"]
        return [p for p in paths if p.is_dir() and p not in self.folder.parents]

    def _namespace_prefix(self) -> list[str]:
        """A command prefix that runs the rest in a private mount namespace with self.hidden covered
        by empty tmpfs mounts; [] (and a note) where that is not allowed."""
        if os.geteuid() != 0 or not shutil.which("unshare"):
            print("smoke: not root or no unshare: the checkout's .venv/core/app stay visible")
            self.hidden = []
            return []
        mounts = "; ".join(f"mount -t tmpfs tmpfs {shlex.quote(str(p))}" for p in self.hidden)
        prefix = ["unshare", "--mount", "--propagation", "private", "sh", "-ec", f'{mounts}; exec "$@"', "sh"]
        listing = subprocess.run(prefix + ["ls", "-A", str(self.hidden[0])], capture_output=True, text=True)
        if listing.returncode != 0 or listing.stdout.strip():
            print(f"smoke: cannot hide the checkout (unshare/mount refused: {listing.stderr.strip()[:120]}); "
                  "the checkout's .venv/core/app stay visible")
            self.hidden = []
            return []
        return prefix

    def command(self, args: list[str]) -> list[str]:
        return self.prefix + [str(self.program)] + [str(a) for a in args]

    def run(self, args: list[str], expect: int = 0, timeout: float = 900):
        """Run the program with ``args`` in the work folder; (stdout, stderr, seconds). Fails the check
        when the exit code is not ``expect`` or a Python traceback shows on stderr."""
        start = time.perf_counter()
        done = subprocess.run(self.command(args), cwd=self.work, env=self.env, capture_output=True, text=True,
                              timeout=timeout)
        seconds = time.perf_counter() - start
        shown = " ".join(str(a) for a in args)
        check(done.returncode == expect, f"semirail {shown}: exit code {done.returncode}, not {expect}; "
                                         f"stderr: {done.stderr.strip()[-600:]}")
        check("Traceback" not in done.stderr, f"semirail {shown}: traceback on stderr: {done.stderr[-800:]}")
        return done.stdout, done.stderr, seconds

    def run_json(self, args: list[str], **kwargs):
        out, err, seconds = self.run(args, **kwargs)
        try:
            return json.loads(out), seconds
        except json.JSONDecodeError:
            raise CheckFailed(f"semirail {' '.join(map(str, args))}: stdout is not JSON: {out[:300]!r}") from None

    def cache_root(self) -> Path:
        return self.home / ".cache" / "semirail"


def snapshot(folder: Path) -> dict[str, tuple[int, int]]:
    """Every file under ``folder``: relative path -> (size, modification time in ns)."""
    found = {}
    for base, _dirs, files in os.walk(folder):
        for name in files:
            path = Path(base) / name
            st = path.lstat()
            found[str(path.relative_to(folder))] = (st.st_size, st.st_mtime_ns)
    return found


def kernels(cache: Path) -> dict[str, int]:
    """numba's cached kernels under ``cache``: path -> modification time in ns."""
    return {str(p): p.stat().st_mtime_ns for p in cache.rglob("*.nbc")}


def finite(value) -> bool:
    return isinstance(value, (int, float)) and math.isfinite(value)


# ------------------------------------------------------------------------------------------ the checks
def check_help(b: Bundle, timings: dict) -> str:
    out, _err, timings["--version, cold"] = b.run(["--version"])
    check(re.fullmatch(r"semirail \d+\.\d+\.\d+\S*", out.strip()) is not None, f"--version printed {out!r}")
    _out, _err, timings["--version, warm"] = b.run(["--version"])
    out, _err, _s = b.run(["--help"])
    missing = [f for f in FAMILIES if f not in out]
    check(not missing, f"--help does not list {missing}")
    _out, err, _s = b.run(["no-such-command"], expect=2)
    check("unknown command" in err, f"an unknown command says {err!r}")
    return f"{len(FAMILIES)} command families listed"


def check_run_cold_warm(b: Bundle, timings: dict) -> str:
    args = ["run", "--speed", "250", "--duration", "4", "--settling", "1", "--rails", "rigid"]
    first, timings["run 4 s rigid, cold (compiles kernels)"] = b.run_json(args)
    check(first["status"] == "ok" and first["simulated_s"] == 4.0, f"run: {first['status']}, {first['simulated_s']} s")
    cache = b.cache_root()
    compiled = kernels(cache)
    check(compiled, f"no numba kernel was cached under {cache}")
    numba_dirs = {Path(p).relative_to(cache).parts[1] for p in compiled}
    check(numba_dirs == {"numba"}, f"kernels outside the numba cache folder: {numba_dirs}")
    check(any(cache.glob("*/pycache")), "core's bytecode was not cached in the per-user folder")
    second, timings["run 4 s rigid, warm (cached kernels)"] = b.run_json(args)
    again = kernels(cache)
    recompiled = [p for p, t in again.items() if compiled.get(p) != t]
    check(not recompiled, f"the second start compiled {len(recompiled)} kernels again: {recompiled[:3]}")
    # the same inputs on the same machine give the same results bit for bit (README, Reproducibility)
    same = {k for k in first if k not in ("wall_time_s", "realtime_factor") and first[k] != second[k]}
    check(not same, f"the warm run differs from the cold one in {same}")
    return f"{len(compiled)} kernels cached under ~/.cache/semirail/<build>/numba, all reused"


def check_run_20s(b: Bundle, timings: dict) -> str:
    project = b.folder / "_internal" / "projects" / "example.h5"
    check(project.is_file(), f"the bundled example project is missing: {project}")
    result, timings["run 20 s on the example project"] = b.run_json(
        ["run", "--project", project, "--speed", "300", "--duration", "20"])
    check(result["status"] == "ok" and result["simulated_s"] == 20.0, f"20 s run: {result['status']}")
    w = result["ride_index"]["lateral"]
    # GB 5599-85 (Table 1 of the paper): a car that rides at all rates between 1 (perfect) and 5
    check(finite(w) and 1.0 < w < 5.0, f"20 s run: lateral W = {w}")
    return f"W_lateral = {w:.3f}, wall {result['wall_time_s']:.1f} s"


def check_track(b: Bundle, timings: dict) -> str:
    result, timings["track generate"] = b.run_json(
        ["track", "generate", "--spectrum", "german-low", "--length", "200", "--dx", "0.25", "--seed", "1",
         "--out", "track.csv"])
    # 200 m at 0.25 m: 801 samples, both ends included; the CSV adds one header line
    check(result["rows"] == 801, f"track generate: {result['rows']} rows, not 801")
    lines = (b.work / "track.csv").read_text().splitlines()
    check(len(lines) == 802 and lines[0].split(",")[0] == "s_m", f"track.csv: {len(lines)} lines, header {lines[0]!r}")
    check(abs(float(lines[-1].split(",")[0]) - 200.0) < 1e-9, f"track.csv ends at s = {lines[-1].split(',')[0]}")
    rms = result["rms_mm"]
    check(all(finite(v) and v > 0 for v in rms.values()), f"track generate: rms {rms}")
    return f"801 rows, rms vertical {rms['vertical']:.2f} mm"


def check_ride_index(b: Bundle, timings: dict) -> str:
    # a lateral sine of 0.05 g at 2 Hz, 36 s at 200 Hz: two 18 s sections of whole periods, so each
    # section's spectrum holds the one line exactly. GB 5599-85 for one harmonic (core/evaluate/
    # ride_index.py's docstring, the paper's eq. (2)): W = 7.08 (A^3 F(f) / f)^(1/10), lateral
    # F(f) = 0.8 f^2 below 5.4 Hz.
    amplitude_g, f, fs = 0.05, 2.0, 200
    rows = ["t_s,ay_g"] + [f"{i / fs:.6f},{amplitude_g * math.sin(2 * math.pi * f * i / fs):.12e}"
                           for i in range(36 * fs)]
    (b.work / "sine.csv").write_text("\n".join(rows) + "\n")
    result, timings["ride-index"] = b.run_json(
        ["ride-index", "--input", "sine.csv", "--column", "ay_g", "--fs", fs, "--direction", "lateral",
         "--unit", "g"])
    expected = 7.08 * (amplitude_g ** 3 * 0.8 * f ** 2 / f) ** 0.1
    # W goes as A^0.3: the 12-digit samples and the FFT's rounding move it by far less than 1e-6
    check(len(result["sections"]) == 2, f"ride-index: {len(result['sections'])} sections, not 2")
    check(abs(result["W"] - expected) < 1e-6 * expected, f"ride-index: W = {result['W']}, closed form {expected}")
    return f"W = {result['W']:.4f} (closed form {expected:.4f})"


def check_contact(b: Bundle, timings: dict) -> str:
    result, timings["contact conicity"] = b.run_json(["contact", "conicity", "--wheel", "S1002", "--rail", "UIC60"])
    lam = result["conicity"]
    # new S1002 wheels on UIC60 rails at 1:40 run at an equivalent conicity of roughly 0.1 to 0.3 at
    # 3 mm amplitude (EN 15302's usual range for new profiles); the suite tests the exact curve
    check(finite(lam) and 0.1 < lam < 0.3, f"contact conicity: {lam}")
    result, timings["contact creep"] = b.run_json(
        ["contact", "creep", "--law", "fastsim", "--normal-force", "70000", "--a", "0.006", "--b", "0.004",
         "--mu", "0.3", "--ksi-x", "0.001", "--ksi-y", "0.002", "--spin", "0.1"])
    force = math.hypot(result["Fx"], result["Fy"])
    # Coulomb: the tangential force can never exceed mu N = 0.3 x 70 kN
    check(finite(force) and 0 < force <= 0.3 * 70000 * (1 + 1e-9), f"contact creep: |F| = {force} N > mu N")
    return f"conicity {lam:.3f}; creep force {force:.0f} N <= mu N = 21000 N"


def check_damper(b: Bundle, timings: dict) -> str:
    amplitude = 0.01
    result, timings["damper loop"] = b.run_json(
        ["damper", "loop", "--paper", "--current", "2.5", "--amplitude", amplitude, "--frequency", "0.5",
         "--out", "loop.csv"])
    # 2 periods of 0.5 Hz at 1 kHz: 4000 intervals, 4001 samples
    check(result["samples"] == 4001, f"damper loop: {result['samples']} samples")
    peak, energy = result["peak_force_N"], result["energy_last_cycle_J"]
    # a dissipative loop encloses a positive area, inside the rectangle 2 A x 2 F_peak
    check(finite(peak) and peak > 0 and 0 < energy <= 4 * amplitude * peak,
          f"damper loop: F_peak {peak} N, loop energy {energy} J")
    return f"F_peak {peak:.0f} N, {energy:.1f} J per cycle <= {4 * amplitude * peak:.1f} J"


def check_quarter_car(b: Bundle, timings: dict) -> str:
    result, timings["quarter-car"] = b.run_json(["quarter-car", "--points", "41", "--out", "qc.csv"])
    lines = (b.work / "qc.csv").read_text().splitlines()
    check(lines[0].replace(" ", "") == "f_hz,passive,sh,add,sh_add" and len(lines) == 42,
          f"qc.csv: header {lines[0]!r}, {len(lines)} lines")
    # SH and ADD cross above the body's resonance (README, Figs. 8-9); for the defaults the body on its
    # suspension alone resonates at sqrt(k2 / m2) / 2 pi = sqrt(2e4 / 400) / 2 pi = 1.13 Hz
    cross = result["f_cross_hz"]
    check(finite(cross) and math.sqrt(2e4 / 400) / (2 * math.pi) < cross < 30, f"quarter-car: f_cross {cross}")
    return f"f_cross {cross:.2f} Hz"


def check_study(b: Bundle, timings: dict) -> str:
    project = b.work / "study.h5"
    shutil.copyfile(b.folder / "_internal" / "projects" / "example.h5", project)
    common = ["--project", project, "--duration", "19", "--settling", "1", "--rails", "rigid", "--workers", "1"]
    grid = ["--speeds", "250", "--strategies", "sh", "--tau1", "0,20", "--tau2", "0"]
    result, timings["study delay-map (3 cases)"] = b.run_json(
        ["study", "delay-map", *common, *grid, "--name", "smoke"])
    # two delay cases and their passive reference
    check((result["total"], result["run"], result["failed"]) == (3, 3, 0), f"study delay-map: {result}")
    shown, _s = b.run_json(["study", "summary", "--project", project, "--name", "smoke"])
    (entry,) = shown["results"]
    w_ref, improvement = entry["reference_W"], entry["improvement"]
    check(shown["cases_total"] == shown["cases_done"] == 3, f"study summary: {shown['cases_done']} of "
                                                             f"{shown['cases_total']} cases")
    check(finite(w_ref) and len(improvement) == 2 and all(finite(v) and -1 < v < 1 for v in improvement.values()),
          f"study summary: reference_W {w_ref}, improvements {improvement}")
    # the same study in a study file, on two worker processes of the bundle's own program (spawned: the
    # frozen executable must start them as workers, not as a second application): the same W
    result, timings["study on worker processes (3 cases)"] = b.run_json(
        ["study", "delay-map", "--project", project, "--duration", "19", "--settling", "1", "--workers", "2",
         "--processes", *grid, "--out", b.work / "processes.h5"])
    check((result["total"], result["run"], result["failed"]) == (3, 3, 0), f"study --processes: {result}")
    again, _s = b.run_json(["study", "summary", b.work / "processes.h5"])
    check(again["results"][0]["R"] == entry["R"] and again["results"][0]["reference_W"] == w_ref,
          f"study --processes: R {again['results'][0]['R']} against {entry['R']}")
    # the bundle has no Dask (semirail.spec): the Dask executor must refuse with a message, not crash
    _out, err, _s = b.run(["study", "seeds", *common, "--name", "dask", "--seeds", "3", "--scheduler", "local"],
                          expect=2)
    check("dask" in err.lower(), f"study --scheduler local: {err!r}")
    return (f"3 cases stored, W_ref {w_ref:.3f}, the same on two worker processes; the Dask executor refuses "
            f"with a message")


def check_ride_spread(b: Bundle, timings: dict) -> str:
    result, timings["ride-spread (2 seeds)"] = b.run_json(
        ["ride-spread", "--speed", "250", "--duration", "19", "--settling", "1", "--rails", "rigid", "--seeds", "2"])
    lateral = result["ride_index"]["lateral"]
    w1, w2 = lateral["values"]
    # two samples: mean (w1 + w2)/2, sample deviation |w1 - w2|/sqrt 2, and the 95 % half-width
    # t(0.975, 1 degree of freedom) s / sqrt 2 with Student's t = 12.706 (any t table)
    expected = ((w1 + w2) / 2, abs(w1 - w2) / math.sqrt(2), 12.706 * abs(w1 - w2) / 2)
    got = (lateral["mean"], lateral["std"], lateral["half_width"])
    # 1e-4 relative: the table's t has five digits
    check(all(abs(g - e) <= 1e-4 * abs(e) + 1e-12 for g, e in zip(got, expected)), f"ride-spread: {got} vs {expected}")
    return f"W {w1:.3f}, {w2:.3f}: mean, std, 95 % half-width as by hand"


def check_critical_speed(b: Bundle, timings: dict) -> str:
    result, timings["critical-speed (1 s)"] = b.run_json(
        ["critical-speed", "--start", "400", "--end", "380", "--decel", "20"])
    # the default car's critical speed is 605.5 km/h (README, Fig. 4; tests/regression): at 400 km/h
    # a disturbed car must settle, so the search reports that it was stable at its start speed
    check(result["status"] == "ok" and result["finding"] == "stable_at_start" and result["critical_speed_kmh"] is None,
          f"critical-speed 400 -> 380 km/h: {result}")
    return "stable at 400 km/h, as below 605.5 km/h it must be"


def check_bench(b: Bundle, timings: dict) -> str:
    result, timings["bench --quick"] = b.run_json(["bench", "--quick"])
    # the engine and SciPy's RK45 (rtol 1e-3) integrate the same 2 s: a second method; 1 mm bounds the
    # wheelsets' lateral difference well above RK45's tolerance on a few-mm motion
    diff = result["max_difference_wheelset_y_m"]
    check(result["status"] == "ok" and finite(diff) and diff < 1e-3, f"bench: status {result['status']}, diff {diff}")
    return f"engine vs SciPy: {diff * 1e3:.3f} mm apart, {result['speedup']:.0f} x faster"


def check_desktop_entry(b: Bundle, timings: dict) -> str:
    entry = b.folder / "share" / "applications" / "semirail.desktop"
    icon = b.folder / "share" / "icons" / "hicolor" / "scalable" / "apps" / "semirail.svg"
    check(entry.is_file() and icon.is_file() and (b.folder / "install.sh").is_file(),
          "the bundle lacks its desktop entry, icon or install.sh")
    prefix = b.work / "prefix"
    done = subprocess.run(["bash", str(b.folder / "install.sh"), "--prefix", str(prefix)], env=b.env,
                          capture_output=True, text=True)
    check(done.returncode == 0, f"install.sh: {done.stderr.strip()}")
    installed = (prefix / "share" / "applications" / "semirail.desktop").read_text()
    check(f'Exec="{b.program}" %f' in installed, f"installed entry's Exec: {installed}")
    check((prefix / "bin" / "semirail").resolve() == b.program.resolve(), "install.sh's semirail link")
    if shutil.which("desktop-file-validate"):
        for path in (entry, prefix / "share" / "applications" / "semirail.desktop"):
            v = subprocess.run(["desktop-file-validate", str(path)], capture_output=True, text=True)
            check(v.returncode == 0 and "error" not in v.stdout.lower(), f"desktop-file-validate {path}: {v.stdout}")
    done = subprocess.run(["bash", str(b.folder / "install.sh"), "--prefix", str(prefix), "--uninstall"],
                          env=b.env, capture_output=True, text=True)
    check(done.returncode == 0 and not (prefix / "bin" / "semirail").exists(), f"install.sh --uninstall: {done.stderr}")
    return "installed into a scratch prefix and removed" + (
        ", validated" if shutil.which("desktop-file-validate") else " (desktop-file-validate not installed)")


# ------------------------------------------------------------------------------------------ the GUI
def read_xwd(path: Path) -> tuple[int, int, list[array.array], list[bytes]]:
    """Xvfb's frame buffer file (XWD at 32 bits per pixel): width, height, the rows as 32-bit pixel
    values (0 is black) and as RGB bytes."""
    data = path.read_bytes()
    for order in (">", "<"):
        fields = struct.unpack(order + "25I", data[:100])
        if fields[1] == 7:  # XWD file version
            break
    else:
        raise CheckFailed(f"{path} is not an XWD file")
    header_size, bpp, bytes_per_line, ncolors = fields[0], fields[11], fields[12], fields[19]
    width, height, byte_order = fields[4], fields[5], fields[7]
    check(bpp == 32 and byte_order == 0, f"frame buffer at {bpp} bits per pixel, byte order {byte_order}: "
                                         "expected 32, LSBFirst (x86)")
    start = header_size + 12 * ncolors
    pixels, rgb_rows = [], []
    for y in range(height):
        row = data[start + y * bytes_per_line: start + y * bytes_per_line + 4 * width]
        pixels.append(array.array("I", row))
        rgb = bytearray(3 * width)  # a pixel 0x00RRGGBB lies in memory as B, G, R, 0
        rgb[0::3], rgb[1::3], rgb[2::3] = row[2::4], row[1::4], row[0::4]
        rgb_rows.append(bytes(rgb))
    return width, height, pixels, rgb_rows


def write_png(path: Path, width: int, height: int, rows: list[bytes]) -> None:
    """An 8-bit RGB PNG of ``rows`` (standard library only)."""
    def chunk(kind: bytes, body: bytes) -> bytes:
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body))
    raw = b"".join(b"\0" + r for r in rows)
    path.write_bytes(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0))
                     + chunk(b"IDAT", zlib.compress(raw, 6)) + chunk(b"IEND", b""))


def check_gui(b: Bundle, timings: dict, out: Path) -> str:
    xvfb = shutil.which("Xvfb")
    check(xvfb is not None, "Xvfb is not installed (apt-get install xvfb)")
    fbdir = Path(tempfile.mkdtemp(dir=b.work))
    settings = b.home / ".config" / "SemiRail" / "SemiRail.conf"
    notes = []
    for run_name in ("first", "second"):  # numba kernels: compiled by the commands before
        read_fd, write_fd = os.pipe()
        server = subprocess.Popen([xvfb, "-displayfd", str(write_fd), "-screen", "0", "1600x1000x24", "-fbdir",
                                   str(fbdir), "-nolisten", "tcp", "-br"], pass_fds=(write_fd,),
                                  stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        os.close(write_fd)
        with os.fdopen(read_fd) as pipe:
            display = pipe.readline().strip()
        check(display.isdigit(), f"Xvfb did not start (display {display!r})")
        log = open(b.work / f"gui-{run_name}.log", "w+")
        app = None
        try:  # the app, the X server and the log end here whatever happens
            if settings.exists():
                settings.unlink()  # so the example appears in the recent list only once the window opened it
            start = time.perf_counter()
            app = subprocess.Popen(b.command([]), cwd=b.work, stdout=log, stderr=subprocess.STDOUT,
                                   env={**b.env, "DISPLAY": f":{display}", "QT_QPA_PLATFORM": "xcb",
                                        "LIBGL_ALWAYS_SOFTWARE": "1"})
            # the window adds the project it opened to the recent list (QSettings) once it is loaded
            while not (settings.exists() and "example.h5" in settings.read_text(errors="replace")):
                check(app.poll() is None, f"the GUI exited with code {app.returncode}: {tail(log)}")
                check(time.perf_counter() - start < 300, f"the GUI did not open the example in 300 s: {tail(log)}")
                time.sleep(0.2)
            timings[f"GUI opens the example, {run_name}"] = time.perf_counter() - start
            time.sleep(5)  # the first page draws its plots from background work
            check(app.poll() is None, f"the GUI exited with code {app.returncode}: {tail(log)}")
            width, height, pixels, rows = read_xwd(fbdir / "Xvfb_screen0")
        finally:
            if app is not None and app.poll() is None:
                app.send_signal(signal.SIGTERM)
                try:
                    app.wait(30)
                except subprocess.TimeoutExpired:
                    app.kill()
                    app.wait()
            server.terminate()
            server.wait(30)
            printed = tail(log)
            log.close()
        check("Traceback" not in printed, f"the GUI printed a traceback: {printed}")
        drawn = 1 - sum(r.count(0) for r in pixels) / (width * height)
        colours = {v for r in pixels[::4] for v in r[::4]}
        # -br makes the empty screen black: the window must cover a good part of it with many colours
        check(drawn > 0.25 and len(colours) > 50, f"GUI {run_name}: {drawn:.0%} of the screen drawn, "
                                                   f"{len(colours)} colours")
        write_png(out / f"gui-{run_name}.png", width, height, rows)
        notes.append(f"{run_name}: {drawn:.0%} drawn, {len(colours)} colours")
    return "; ".join(notes) + f" (screens in {out})"


def tail(log) -> str:
    log.flush()
    log.seek(0)
    return log.read()[-1500:]


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("bundle", nargs="?", default=str(REPO / "dist" / "semirail"))
    parser.add_argument("--out", default=None, help="folder for the GUI's screens (default: a temporary one)")
    args = parser.parse_args(argv)
    folder = Path(args.bundle).resolve()
    if not (folder / "semirail").is_file():
        print(f"smoke: no bundle at {folder} (build it with: bash packaging/build.sh)", file=sys.stderr)
        return 1
    with tempfile.TemporaryDirectory(prefix="semirail-smoke-") as scratch:
        out = Path(args.out).resolve() if args.out else Path(scratch) / "screens"
        out.mkdir(parents=True, exist_ok=True)
        b = Bundle(folder, Path(scratch))
        if b.hidden:
            print("smoke: hidden from the bundle: " + ", ".join(str(p) for p in b.hidden))
        before = snapshot(folder)
        timings: dict[str, float] = {}
        steps = [check_help, check_run_cold_warm, check_track, check_ride_index, check_contact, check_damper,
                 check_quarter_car, check_ride_spread, check_critical_speed, check_study, check_bench,
                 check_run_20s, check_desktop_entry, functools.partial(check_gui, out=out)]
        failed = 0
        for step in steps:
            name = getattr(step, "func", step).__name__.removeprefix("check_")
            started = time.perf_counter()
            try:
                note = step(b, timings)
                print(f"smoke: ok   {name:18s} {time.perf_counter() - started:6.1f} s  {note}")
            except (CheckFailed, subprocess.TimeoutExpired, KeyError, TypeError, OSError) as exc:
                failed += 1
                print(f"smoke: FAIL {name:18s} {time.perf_counter() - started:6.1f} s  "
                      f"{type(exc).__name__}: {exc}")
            sys.stdout.flush()
        changed = sorted(set(before.items()) ^ set(snapshot(folder).items()))
        if changed:
            failed += 1
            print(f"smoke: FAIL the bundle's files changed: {sorted({c[0] for c in changed})[:10]}")
        print("smoke: wall times [s]: " + "; ".join(f"{k} {v:.1f}" for k, v in timings.items()))
        size = sum(s for s, _t in before.values())
        print(f"smoke: bundle {size / 2**20:.0f} MiB in {len(before)} files; "
              f"{'all checks passed' if not failed else f'{failed} of {len(steps) + 1} checks FAILED'}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
