# libex.awk -- prints the C program NAME (awk -v name=NAME.c) of the
# EXAMPLES of libgranum(3): the .nf block whose first line is the comment
#   .\" example program: NAME.c
# with the man escapes undone (\- - , \(aq ' , \(dq " , \& nothing, \e \).
# mk/libexamples.am builds the programs; tests/tools/examples.sh runs them.
$0 == ".\\\" example program: " name { on = 1; found = 1; next }
on && /^\.fi/ { on = 0; next }
on && /^\.\\"/ { next }
on {
  line = $0
  gsub(/\\-/, "-", line)
  gsub(/\\\(aq/, "'", line)
  gsub(/\\\(dq/, "\"", line)
  gsub(/\\&/, "", line)
  gsub(/\\e/, "\\", line)
  print line
}
END { if (!found) { print "libex.awk: no program " name > "/dev/stderr"; exit 1 } }
