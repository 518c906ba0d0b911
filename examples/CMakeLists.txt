# The example-building generator and other example programs.
# examples/embed is NOT built here: it is a separate project built against an installed qaview
# (see tests/examples).
add_subdirectory(building)
