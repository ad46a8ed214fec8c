#!/bin/sh
. "$top_srcdir/tests/tools/lib.sh"
skip "not written yet"
done_testing
