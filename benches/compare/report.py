#!/usr/bin/env python3
"""Table of medians and ratios from py_bench.py / rust_bench.py JSON lines.
Usage: report.py PY.jsonl RUST.jsonl"""
import json
import sys


def load(path):
    rows = {}
    extra = []
    try:
        lines = open(path).read().splitlines()
    except OSError:
        return rows, extra
    for ln in lines:
        try:
            d = json.loads(ln)
        except ValueError:
            continue
        if d.get('task') in ('versions', 'startup'):
            extra.append(d)
            continue
        rows[(d['task'], d.get('n'))] = d
    return rows, extra


def fmt(s):
    if s is None:
        return 'n/a'
    for unit, k in (('s', 1), ('ms', 1e-3), ('us', 1e-6), ('ns', 1e-9)):
        if s >= k:
            return '%.3g %s' % (s / k, unit)
    return '%.3g ns' % (s * 1e9)


def main():
    py, pyx = load(sys.argv[1])
    rs, rsx = load(sys.argv[2]) if len(sys.argv) > 2 else ({}, [])
    for d in pyx + rsx:
        print('#', json.dumps(d))
    pairs = []
    for (task, n), d in sorted(py.items(), key=lambda kv: (kv[0][0], kv[0][1] or 0)):
        rtask = 'rhs' if task == 'rhs_pydy' else task
        pairs.append((task, n, d, rs.get((rtask, n))))
    for (task, n), d in rs.items():
        if (task, n) not in py:
            pairs.append((task, n, None, d))
    w = '%-16s %3s  %-12s %-12s %-9s  %s'
    print(w % ('task', 'n', 'python', 'pydy-rs', 'py/rs', 'notes'))
    for task, n, p, r in pairs:
        ps = p.get('median_s') if p else None
        rsv = r.get('median_s') if r else None
        ratio = '%.3g' % (ps / rsv) if ps and rsv else 'n/a'
        notes = []
        if p:
            notes.append(p.get('error') or p.get('detail', ''))
        if r:
            notes.append('rs: ' + (r.get('error') or r.get('detail', '')))
        print(w % (task, n if n is not None else '', fmt(ps) if p and 'error' not in p else 'n/a',
                   fmt(rsv) if r and 'error' not in r else 'n/a', ratio, ' | '.join(notes)))


if __name__ == '__main__':
    main()
