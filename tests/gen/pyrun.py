#!/usr/bin/env python3
"""pyrun.py -- several of the tests' Python generators in one interpreter.

    pyrun.py OUT SCRIPT ARG... [:: OUT SCRIPT ARG...]...

Each SCRIPT runs in turn as its own __main__ (runpy.run_path: fresh
globals; sys.argv = [SCRIPT, ARG...]) with its standard output (file
descriptor 1, so that C libraries' output goes there too) written to OUT;
standard error is this program's.  A script that fails (an exception, or
a non-zero exit status) has the reason on standard error and makes the exit
status 1; the scripts after it still run.  This program's own standard
output has a line "OUT<TAB>STATUS" for each script, in turn (STATUS: its
exit status; 1 for an exception), for a caller that judges them one by one.

Why: h5md.sh runs twenty Python steps (tests/gen/h5-latest.py and
tests/gen/h5-corrupt.py six times each, tests/tools/h5md-check.py twice,
its own scripts), and importing h5py and numpy costs ~0.2 s of CPU a
process.
"""
import os
import runpy
import sys
import traceback


def run(out, script, args):
    sys.stdout.flush()
    saved = os.dup(1)
    fd = os.open(out, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o666)
    os.dup2(fd, 1)
    os.close(fd)
    code = 0
    try:
        sys.argv = [script] + args
        runpy.run_path(script, run_name='__main__')
    except SystemExit as e:
        if e.code not in (None, 0):
            print('pyrun.py: %s: exit %s' % (script, e.code), file=sys.stderr)
            code = e.code if isinstance(e.code, int) else 1
    except Exception:
        traceback.print_exc()
        print('pyrun.py: %s failed' % script, file=sys.stderr)
        code = 1
    sys.stdout.flush()
    os.dup2(saved, 1)
    os.close(saved)
    print('%s\t%d' % (out, code))
    sys.stdout.flush()
    return code == 0


def main(argv):
    groups, cur = [], []
    for a in argv + ['::']:
        if a == '::':
            if cur:
                groups.append(cur)
            cur = []
        else:
            cur.append(a)
    if not groups or any(len(g) < 2 for g in groups):
        print('usage: pyrun.py OUT SCRIPT ARG... [:: OUT SCRIPT ARG...]...',
              file=sys.stderr)
        return 2
    status = 0
    for g in groups:
        if not run(g[0], g[1], g[2:]):
            status = 1
    return status


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
