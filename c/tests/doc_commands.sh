# Commands docs/c.md and c/README.md show, one per line. python/tests/c/test_docs_commands.py
# checks each: make lines with `make -n` (the target exists and would run), the others for
# real from the repository root.
make -C c
make -C c test
make -C c bench
make -C c fuzz-long FUZZ_SECONDS=14400
c/build/djir-decode --stats c/tests/sample.log
