"""Pinocchio's C++ rnea, crba and aba in a C++ loop, next to scara-sym's compiled batch (`scara-sym bench --cpp`).

    res = cpp_loop(model, points=10_000)      # {"rnea": us per point, "crba": ..., "aba": ...} or {"why": ...}

The Python side of a Pinocchio call costs more than its arithmetic, so the fair peer for a compiled
batch is Pinocchio's own C++ in a C++ loop. The program (written here, about 40 lines against
Pinocchio's public C++ API) loads the very model the benchmark built (`pin.Model.saveToText`), makes
`points` random states and times one loop of each algorithm over them (best of `repeat`). It is
built against the headers and libraries of the pip package `pin` (its cmeel prefix) and Eigen's
headers (the pip package `cmeel-eigen`, else /usr/include/eigen3), with the compile definitions of
Pinocchio's CMake target, by $CXX or `c++` -O3, once per source and compiler into the cache
(<cache>/cpp/<sha256>/loop, where <cache> is $SCARA_SYM_CACHE or ~/.cache/scara_sym): the first
run takes a minute or two to compile. Anything missing gives {"why": ...} saying what.
"""
from __future__ import annotations

import hashlib
import os
import shlex
import shutil
import subprocess
import tempfile
from pathlib import Path

__all__ = ["cpp_loop", "SOURCE"]

SOURCE = r"""// scara-sym bench: Pinocchio's rnea, crba and aba in a C++ loop over random states
#include <pinocchio/multibody.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/serialization.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

int main(int argc, char** argv) {
  if (argc < 4) return 2;
  pinocchio::Model model;
  model.loadFromText(argv[1]);
  pinocchio::Data data(model);
  const int N = std::atoi(argv[2]), R = std::atoi(argv[3]);
  std::vector<Eigen::VectorXd> q(N), v(N), a(N);
  for (int k = 0; k < N; ++k) {
    q[k] = Eigen::VectorXd::Random(model.nq); v[k] = Eigen::VectorXd::Random(model.nv);
    a[k] = Eigen::VectorXd::Random(model.nv);
  }
  double sink = 0, best[3] = {1e300, 1e300, 1e300};
  for (int r = 0; r < R; ++r) {
    for (int which = 0; which < 3; ++which) {
      auto t0 = std::chrono::steady_clock::now();
      for (int k = 0; k < N; ++k) {
        if (which == 0) sink += pinocchio::rnea(model, data, q[k], v[k], a[k])[0];
        else if (which == 1) sink += pinocchio::crba(model, data, q[k], pinocchio::Convention::WORLD)(0, 0);
        else sink += pinocchio::aba(model, data, q[k], v[k], a[k], pinocchio::Convention::WORLD)[0];
      }
      double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() / N;
      if (us < best[which]) best[which] = us;
    }
  }
  std::printf("rnea %.6f\ncrba %.6f\naba %.6f\nsink %g\n", best[0], best[1], best[2], sink);
  return 0;
}
"""

#: the compile definitions of Pinocchio's CMake target (its variant of joint models needs the larger MPL limits)
DEFINES = ("BOOST_MPL_LIMIT_LIST_SIZE=30", "BOOST_MPL_LIMIT_VECTOR_SIZE=30", "BOOST_MPL_CFG_NO_PREPROCESSED_HEADERS",
           "BOOST_FUSION_INVOKE_MAX_ARITY=12", "PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION", "NDEBUG")
FLAGS = ("-O3", "-std=c++17")


def _prefix(pin) -> Path | None:
    for parent in Path(pin.__file__).resolve().parents:
        if parent.name == "cmeel.prefix":
            return parent
    return None


def cpp_loop(model, points: int = 10_000, repeat: int = 5, progress=None) -> dict:
    """us per point of Pinocchio's C++ rnea, crba, aba over `points` random states of `model` (a
    pinocchio.Model), best of `repeat`; {"why": reason} when the program cannot be built or run."""
    import pinocchio as pin

    prefix = _prefix(pin)
    if prefix is None or not (prefix / "include" / "pinocchio").is_dir():
        return {"why": "the installed pin package has no C++ headers (no cmeel prefix with include/pinocchio)"}
    eigen = next((p for p in (prefix / "include" / "eigen3", Path("/usr/include/eigen3")) if (p / "Eigen").is_dir()), None)
    if eigen is None:
        return {"why": "no Eigen headers: pip install cmeel-eigen (or the system's libeigen3-dev)"}
    cxx = shlex.split(os.environ.get("CXX", "").strip() or "c++")
    if shutil.which(cxx[0]) is None:
        return {"why": f"no C++ compiler: {cxx[0]!r} is not on PATH (set CXX)"}
    try:
        version = subprocess.run([*cxx, "--version"], capture_output=True, text=True, timeout=60).stdout
    except (OSError, subprocess.SubprocessError) as e:
        return {"why": f"the C++ compiler {cxx[0]!r} does not run ({e})"}
    cmd = [*cxx, *FLAGS, *(f"-D{d}" for d in DEFINES), f"-I{prefix / 'include'}", f"-I{eigen}", "loop.cpp", "-o", "loop",
           f"-L{prefix / 'lib'}", f"-Wl,-rpath,{prefix / 'lib'}", "-lpinocchio_default", "-lboost_serialization"]
    key = hashlib.sha256("\0".join([SOURCE, version, *cmd]).encode()).hexdigest()
    root = Path(os.environ.get("SCARA_SYM_CACHE") or Path.home() / ".cache" / "scara_sym") / "cpp"
    exe = root / key / "loop"
    if not exe.is_file():
        if progress:
            progress(f"building the C++ loop against Pinocchio's headers ({' '.join(cmd[:3])} ...), once")
        with tempfile.TemporaryDirectory(prefix="scara-sym-cpp-") as tmp:
            (Path(tmp) / "loop.cpp").write_text(SOURCE)
            try:
                p = subprocess.run(cmd, cwd=tmp, capture_output=True, text=True, timeout=1800)
            except (OSError, subprocess.SubprocessError) as e:
                return {"why": f"compiling the C++ loop failed ({e})"}
            if p.returncode != 0:
                err = next((ln for ln in p.stderr.splitlines() if "error" in ln), p.stderr.strip()[:200])
                return {"why": f"compiling the C++ loop failed: {err[:300]}"}
            (root / key).mkdir(parents=True, exist_ok=True)
            os.replace(Path(tmp) / "loop", exe)
    with tempfile.TemporaryDirectory(prefix="scara-sym-cpp-") as tmp:
        model.saveToText(str(Path(tmp) / "model.txt"))
        try:
            p = subprocess.run([str(exe), str(Path(tmp) / "model.txt"), str(int(points)), str(int(repeat))],
                               capture_output=True, text=True, timeout=600)
        except (OSError, subprocess.SubprocessError) as e:
            return {"why": f"running the C++ loop failed ({e})"}
    if p.returncode != 0:
        return {"why": f"the C++ loop exited with status {p.returncode}: {p.stderr.strip()[:200]}"}
    out = dict(line.split() for line in p.stdout.splitlines() if line.strip())
    return {k: float(out[k]) for k in ("rnea", "crba", "aba")} | {"compiler": version.splitlines()[0] if version else cxx[0],
                                                                   "points": int(points)}
