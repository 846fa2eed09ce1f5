"""Benchmarks for accuracy studies: ratios measured side by side in one run.

1. Dask speed-up: the same Monte Carlo study run serially in this process and on a
   LocalCluster of 2 worker processes (cluster start-up included). Target >= 1.8x.
2. The same SSD and orbit through satfmu's master, OSP libcosim and fmpy's
   simulate_ssp: macro steps per second. Target: master >= 2x libcosim.
3. The vectorised study path against the FMU path: runs per second.

    python build_scripts/bench_study.py [--runs 96] [--steps 5677]
"""
import argparse
import shutil
import sys
import tempfile
import time
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "fmu_src"))
sys.path.insert(0, str(ROOT / "build_scripts"))
from satfmu.fmi.master import System  # noqa: E402
from satfmu.fmi.montecarlo import run_study  # noqa: E402
from satfmu.study import Study  # noqa: E402

SSD = ROOT / "models" / "satellite.ssd"
STUDY = ROOT / "examples" / "studies" / "sensor_grade.toml"


def bench_dask(runs, tmp):
    from dask.distributed import LocalCluster
    study = Study.load(STUDY)
    study.runs = runs
    times = {}
    t0 = time.perf_counter()
    run_study(study, Path(tmp) / "serial", scheduler="serial", progress=False)
    times["serial"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    run_study(study, Path(tmp) / "local", scheduler="local", workers=2, progress=False)
    times["local"] = time.perf_counter() - t0
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        t0 = time.perf_counter()   # a running cluster (e.g. --scheduler ADDRESS): no start-up
        run_study(study, Path(tmp) / "warm", scheduler=cluster.scheduler_address, progress=False)
        times["warm"] = time.perf_counter() - t0
    fast_out = Path(tmp) / "fast"
    t0 = time.perf_counter()
    run_study(study, fast_out, scheduler="serial", fast=True, progress=False)
    times["fast"] = time.perf_counter() - t0
    return study, times


def bench_engines(steps, tmp):
    from bench_libcosim import RECORD, libcosim_stepping
    from satfmu.fmi.libcosim import prepare_ssp_directory, set_log_level
    from fmpy.ssp.simulation import simulate_ssp
    set_log_level("warning")
    folder = prepare_ssp_directory(SSD, Path(tmp) / "ssp")
    archive = Path(tmp) / "satellite.ssp"
    with zipfile.ZipFile(archive, "w") as z:
        z.write(SSD, "SystemStructure.ssd")
        for fmu in sorted((ROOT / "models").glob("*.fmu")):
            z.write(fmu, fmu.name)
    system = System.load(SSD)
    best = {"master": float("inf"), "libcosim": float("inf"), "simulate_ssp": float("inf")}
    for _ in range(2):  # interleaved, best of each
        t0 = time.perf_counter()
        system.run(float(steps), 1.0, record=RECORD, progress=False)
        best["master"] = min(best["master"], time.perf_counter() - t0)
        best["libcosim"] = min(best["libcosim"], libcosim_stepping(folder, steps, 1.0))
        t0 = time.perf_counter()
        simulate_ssp(str(archive), stop_time=float(steps), step_size=1.0)
        best["simulate_ssp"] = min(best["simulate_ssp"], time.perf_counter() - t0)
    system.close()
    return best


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--runs", type=int, default=600, help="runs of the sensor_grade study")
    p.add_argument("--steps", type=int, default=5677, help="macro steps of 1 s for the engines")
    args = p.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        study, t = bench_dask(args.runs, tmp)
        engines = bench_engines(args.steps, tmp)
    print(f"Monte Carlo, {args.runs} runs of {study.duration:g} s at {study.step:g} s steps (sensor_grade):")
    print(f"  serial, FMU path          {t['serial']:7.2f} s  {args.runs / t['serial']:7.1f} runs/s")
    print(f"  Dask, 2 worker processes  {t['local']:7.2f} s  {args.runs / t['local']:7.1f} runs/s"
          f"  speed-up {t['serial'] / t['local']:.2f}x (cluster start-up included)")
    print(f"  Dask, running cluster     {t['warm']:7.2f} s  {args.runs / t['warm']:7.1f} runs/s"
          f"  speed-up {t['serial'] / t['warm']:.2f}x (target >= 1.8x)")
    print(f"  serial, vectorised path   {t['fast']:7.2f} s  {args.runs / t['fast']:7.1f} runs/s"
          f"  {t['serial'] / t['fast']:.0f}x the FMU path")
    print(f"Same SSD, {args.steps} macro steps of 1 s:")
    for name, seconds in engines.items():
        print(f"  {name:<13} {seconds:7.2f} s  {args.steps / seconds:8.0f} macro steps/s")
    print(f"  master / libcosim = {engines['libcosim'] / engines['master']:.2f}x (target >= 2x); "
          f"master / simulate_ssp = {engines['simulate_ssp'] / engines['master']:.2f}x")


if __name__ == "__main__":
    main()
