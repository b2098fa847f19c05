# Tests mirror the sources: tests/geom for libgeom, tests/shadow for libshadow, tests/cli for
# the command line. Labels: "parse" marks the input-parsing tests the sanitizer build runs.
