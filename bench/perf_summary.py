#!/usr/bin/env python3
"""Shorten `perf report --stdio --sort dso,symbol` output for a table: template arguments and
parameter lists dropped (CGAL names run to kilobytes), identical short names summed,
unsymbolised addresses of a library grouped as "(LIBRARY, static functions)".

usage: perf report ... | perf_summary.py TOP [ipack-only]
"""
import re
import sys


def strip_nested(s, open_c, close_c):
    out, depth = [], 0
    for ch in s:
        if ch == open_c:
            depth += 1
        elif ch == close_c and depth:
            depth -= 1
        elif depth == 0:
            out.append(ch)
    return ''.join(out)


def short(symbol):
    s = symbol.replace('(anonymous namespace)', '{anon}').replace('operator()', 'operator_call')
    s = strip_nested(s, '<', '>')
    s = strip_nested(s, '(', ')')
    s = s.replace('operator_call', 'operator()')
    s = re.sub(r'\s+(const|\[clone.*\])\s*$', '', s).strip()
    return s.split(' ')[-1] if ' ' in s else s


def main():
    top = int(sys.argv[1])
    only_ipack = len(sys.argv) > 2
    totals = {}
    for line in sys.stdin:
        m = re.match(r'\s*([\d.]+)%\s+(?:[\d.]+%\s+)?(\S+)\s+\[(.)\]\s+(.*\S)', line)
        if not m:
            continue
        pct, dso, sym = float(m.group(1)), m.group(2), m.group(4)
        sym = re.sub(r'(\s+-)+$', '', sym)  # empty columns perf appends (branch/srcline keys)
        name = f'({dso}, static functions)' if sym.startswith('0x') else short(sym)
        if only_ipack and not name.startswith('ipack::'):
            continue
        key = (name, dso)
        totals[key] = max(totals.get(key, 0.0), pct) if only_ipack else totals.get(key, 0.0) + pct
    print('| % time | function | object |')
    print('|---|---|---|')
    for (name, dso), pct in sorted(totals.items(), key=lambda kv: -kv[1])[:top]:
        print(f'| {pct:.1f} | `{name}` | {dso} |')


if __name__ == '__main__':
    main()
