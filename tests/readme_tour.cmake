# The README's API tour must be examples/consumer/concrete_mix.cpp verbatim, so that the code a
# reader copies is the code the package test builds and runs (cmake -P; README, SOURCE).
file(READ ${README} readme)
file(READ ${SOURCE} source)
string(FIND "${readme}" "```cpp\n${source}```\n" at)
if(at EQUAL -1)
  message(FATAL_ERROR "README.md has no ```cpp block equal to ${SOURCE}: copy the file into the README")
endif()
