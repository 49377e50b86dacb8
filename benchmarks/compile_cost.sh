#!/bin/sh
# Compile cost of grainpack's headers and of host programs: CPU seconds (user time) and peak
# memory of one compiler run each, printed as a Markdown table. A header row compiles a file
# that includes only that header (-fsyntax-only: parsing and template instantiation, which is
# all a header costs); a program row compiles the whole program to an object file (-c), as a
# build would. Programs: the two consumer examples (examples/consumer: the shape tour and the
# README's concrete mix tour) with the module headers they include and with grainpack.hpp, and
# the crushed-rock packing example (examples/pack_crushed_rock.cpp) with its own includes and
# with grainpack.hpp. A "-" is a program a revision cannot compile (it lacks the API).
#
#   benchmarks/compile_cost.sh [REV...]
#
# Each REV (a git revision, or . for the work tree; default .) gets a column pair, measured row
# by row in turn so that a change of machine load hits all columns alike. CXX (default g++) and
# CXXFLAGS (default -std=c++20 -O2) choose the compiler and flags. Run it on an idle machine.
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
cxx=${CXX:-g++}
flags=${CXXFLAGS:--std=c++20 -O2}
eigen=$(pkg-config --cflags eigen3 2>/dev/null || echo -I/usr/include/eigen3)
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
trap 'exit 1' INT TERM
[ $# -gt 0 ] || set -- .

# One source tree (include/ and examples/) per revision.
n=0
for rev in "$@"; do
  n=$((n + 1))
  if [ "$rev" = . ]; then
    ln -s "$root" "$scratch/tree$n"
  else
    mkdir -p "$scratch/tree$n"
    git -C "$root" archive "$rev" include examples | tar -x -C "$scratch/tree$n"
  fi
done

# cost <source> <mode flag> <tree>: "seconds | MB", or "- | -" when the compiler fails (e.g. a
# module header that a revision does not have).
cost() {
  if /usr/bin/time -f '%U %M' -o "$scratch/time" $cxx $flags $2 -w -I "$3/include" \
       -I "$3/examples" $eigen "$1" -o "$scratch/out.o" 2> "$scratch/errors"; then
    read -r seconds kilobytes < "$scratch/time"
    printf '%.1f | %d' "$seconds" $((kilobytes / 1024))
  else
    printf -- '- | -'
  fi
}

# row <label> <mode flag> <source>: one table row; in <source>, %T names the tree and %N its
# number.
row() {
  line="| $1 |"
  i=0
  while [ $i -lt $n ]; do
    i=$((i + 1))
    source=$(echo "$3" | sed "s|%T|$scratch/tree$i|; s|%N|$i|")
    line="$line $(cost "$source" "$2" "$scratch/tree$i") |"
  done
  echo "$line"
}

header() {
  printf '#include <%s>\n' "$1" > "$scratch/header_${1##*/}.cpp"
  row "\`$1\`" -fsyntax-only "$scratch/header_${1##*/}.cpp"
}

echo "$cxx $flags ($($cxx -dumpversion)); headers -fsyntax-only, programs -c; columns: $*"
echo
head="| compiled |"
rule="|---|"
for rev in "$@"; do
  head="$head $rev CPU s | $rev peak MB |"
  rule="$rule---:|---:|"
done
echo "$head"
echo "$rule"
header Eigen/Core
for h in shapes/detail/hull shapes/convex_polyhedron shapes/polyhedra analysis/mixture \
         packing/shape_set dem/world io/checkpoint; do
  header "grainpack/$h.hpp"
done
for m in shapes analysis grading contact dem packing structure io grainpack; do
  header "grainpack/$m.hpp"
done

# The host programs: this work tree's consumer examples (examples/consumer: the shape tour
# main.cpp and the README's concrete mix tour), compiled against each revision's headers as
# written (with the module headers they need) and with grainpack.hpp instead; pack_crushed_rock
# of each revision with its own includes and with grainpack.hpp. Quoted includes resolve
# through -I examples.
umbrella() {
  { echo '#include <grainpack/grainpack.hpp>'; grep -v '^#include <grainpack/' "$1"; } > "$2"
}
mkdir -p "$scratch/programs"
umbrella "$root/examples/consumer/main.cpp" "$scratch/programs/shapes_umbrella.cpp"
umbrella "$root/examples/consumer/concrete_mix.cpp" "$scratch/programs/mix_umbrella.cpp"
i=0
while [ $i -lt $n ]; do
  i=$((i + 1))
  { echo '#include <grainpack/grainpack.hpp>'; cat "$scratch/tree$i/examples/pack_crushed_rock.cpp"; } \
    > "$scratch/rock_umbrella$i.cpp"
done
row "consumer shape tour, grainpack.hpp" -c "$scratch/programs/shapes_umbrella.cpp"
row "consumer shape tour, its modules (shapes, analysis, contact)" -c "$root/examples/consumer/main.cpp"
row "README concrete mix tour, grainpack.hpp" -c "$scratch/programs/mix_umbrella.cpp"
row "README concrete mix tour, its modules (io, packing, structure)" -c "$root/examples/consumer/concrete_mix.cpp"
row "pack_crushed_rock, its own includes" -c "%T/examples/pack_crushed_rock.cpp"
row "pack_crushed_rock, grainpack.hpp" -c "$scratch/rock_umbrella%N.cpp"
