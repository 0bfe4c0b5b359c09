#!/usr/bin/env python3
"""Rust side of benches/compare/compare.sh: times the pydy-gen CLI (repeated
process runs, startup subtracted via `pydy-gen --help`) and reads criterion's
rhs estimates.  Prints one JSON object per measurement, like py_bench.py;
a failing subcommand yields {"task": ..., "error": "n/a: <reason>"}.

Usage: rust_bench.py --bin target/release/pydy-gen [--reps 5] [--criterion DIR]
                     [--derive 5,10,15] [--rhs 5,10] [--lqr 5] [--sim 5]
"""
import argparse
import glob
import json
import os
import statistics
import subprocess
import tempfile
import time


def emit(**kw):
    print(json.dumps(kw), flush=True)


def run_times(cmd, reps, stdout=subprocess.DEVNULL):
    ts = []
    for _ in range(reps):
        t0 = time.perf_counter()
        p = subprocess.run(cmd, stdout=stdout, stderr=subprocess.PIPE)
        ts.append(time.perf_counter() - t0)
        if p.returncode != 0:
            msg = p.stderr.decode(errors='replace').strip().splitlines()
            raise RuntimeError('exit %d: %s' % (p.returncode, msg[-1][:200] if msg else ''))
    return statistics.median(ts), ts


def criterion_medians(root):
    """{full_id: median_ns} from target/criterion/**/new/{benchmark,estimates}.json."""
    out = {}
    for est in glob.glob(os.path.join(root, '**', 'new', 'estimates.json'), recursive=True):
        d = os.path.dirname(est)
        try:
            e = json.load(open(est))
            bj = os.path.join(d, 'benchmark.json')
            fid = json.load(open(bj))['full_id'] if os.path.exists(bj) else \
                os.path.relpath(os.path.dirname(d), root)
            out[fid] = e['median']['point_estimate']
        except Exception:  # noqa: BLE001
            continue
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--bin', required=True)
    ap.add_argument('--reps', type=int, default=5)
    ap.add_argument('--criterion', default=None)
    ap.add_argument('--derive', default='5,10,15')
    ap.add_argument('--rhs', default='5,10')
    ap.add_argument('--lqr', default='5')
    ap.add_argument('--sim', default='5')
    a = ap.parse_args()
    ns = lambda s: [int(v) for v in s.split(',') if v]  # noqa: E731
    b = a.bin
    if not os.access(b, os.X_OK):
        for task, lst in (('derive', a.derive), ('linearize+lqr', a.lqr),
                          ('closed_loop_sim', a.sim)):
            for n in ns(lst):
                emit(task=task, n=n, error='n/a: no binary %s' % b)
    else:
        try:
            start, _ = run_times([b, '--help'], a.reps)
            emit(task='startup', median_s=start, detail='pydy-gen --help')
        except Exception as e:  # noqa: BLE001
            start = 0.0
            emit(task='startup', error='n/a: %s' % e)
        tmp = tempfile.mkdtemp()
        jobs = [('derive', n, [b, 'eom', '--links', str(n), '--format', 'text'])
                for n in ns(a.derive)]
        jobs += [('linearize+lqr', n, [b, 'lqr', '--links', str(n)]) for n in ns(a.lqr)]
        jobs += [('closed_loop_sim', n, [b, 'simulate', '--links', str(n), '--lqr', '--json',
                                         os.path.join(tmp, 'x%d.json' % n)]) for n in ns(a.sim)]
        for task, n, cmd in jobs:
            try:
                med, ts = run_times(cmd, a.reps)
                net = med - start
                note = ' (minus startup)'
                if net <= 0.1 * med:
                    net, note = med, ' (within start-up noise: raw time, startup not subtracted)'
                emit(task=task, n=n, median_s=net, raw_median_s=med,
                     runs=len(ts), detail=' '.join(['pydy-gen'] + cmd[1:]) + note)
            except Exception as e:  # noqa: BLE001
                emit(task=task, n=n, error='n/a: %s' % e)
    if a.criterion is not None:
        med = criterion_medians(a.criterion)
        for n in ns(a.rhs):
            key = next((k for k in med if k in ('rhs/%d' % n, 'rhs_%d' % n)
                        or k.endswith('/rhs/%d' % n)), None)
            if key is None:
                emit(task='rhs', n=n, error='n/a: no criterion estimate for rhs/%d under %s'
                     % (n, a.criterion))
            else:
                emit(task='rhs', n=n, median_s=med[key] * 1e-9,
                     detail='criterion %s median (generated code)' % key)


if __name__ == '__main__':
    main()
