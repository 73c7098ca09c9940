#!/usr/bin/env python3
"""Library files over N lines and functions over M lines (signature to closing brace) in
the workspace's crates (tests, benches and #[cfg(test)] modules excluded).

Usage: python3 tools/house_sizes.py [--file 600] [--fn 80]"""
import os, re, sys

FILE_MAX = int(sys.argv[sys.argv.index('--file') + 1]) if '--file' in sys.argv else 600
FN_MAX = int(sys.argv[sys.argv.index('--fn') + 1]) if '--fn' in sys.argv else 80
roots = ['crates/moit-core/src', 'crates/moit-cli/src', 'crates/moit-app/src', 'src']
fn_re = re.compile(r'^\s*(pub(\([a-z]+\))?\s+)?(const\s+)?(unsafe\s+)?fn\s+(\w+)')

def code_lines(text):
    """Lines up to the first #[cfg(test)] module (test modules sit at the end)."""
    lines = text.split('\n')
    for i, l in enumerate(lines):
        if l.strip() == '#[cfg(test)]' and i + 1 < len(lines) and lines[i + 1].lstrip().startswith('mod '):
            return lines[:i]
    return lines

files, fns = [], []
for root in roots:
    for d, _, names in os.walk(root):
        for n in sorted(names):
            if not n.endswith('.rs') or n == 'tests.rs':
                continue
            p = os.path.join(d, n)
            lines = code_lines(open(p, encoding='utf-8').read())
            if len(lines) > FILE_MAX:
                files.append((len(lines), p))
            i = 0
            while i < len(lines):
                m = fn_re.match(lines[i])
                if m and not lines[i].rstrip().endswith(';'):
                    depth, started, j = 0, False, i
                    while j < len(lines):
                        code = re.sub(r'//.*', '', lines[j])
                        code = re.sub(r"'(\\.|[^\\'])'", "''", code)
                        code = re.sub(r'"(\\.|[^"\\])*"', '""', code)
                        depth += code.count('{') - code.count('}')
                        if '{' in code:
                            started = True
                        if started and depth <= 0:
                            break
                        j += 1
                    length = j - i + 1
                    if length > FN_MAX:
                        fns.append((length, f'{p}:{i + 1} {m.group(5)}'))
                i += 1
for n, p in sorted(files, reverse=True):
    print(f'file {n:5} {p}')
for n, f in sorted(fns, reverse=True):
    print(f'fn   {n:5} {f}')
print(f'{len(files)} files over {FILE_MAX} lines, {len(fns)} functions over {FN_MAX} lines')
