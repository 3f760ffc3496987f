# libdjir: one entry point for everything (see README.md).
#   make            build the library, djir-decode, tests, examples (build/)
#   make test       everything CI runs: warning matrix, unit + vector tests, ASan+UBSan,
#                   fuzz smoke, Cortex-M cross-compile + size report, cross-language pytest
#   make bench      reassembler instructions/byte (callgrind), flash and RAM figures
#   make fuzz-long  run every fuzzer for FUZZ_SECONDS (default 3600) each
#   make format-check  clang-format check (also run by the root `make lint`); make format fixes

PYTHON ?= python3
JOBS ?= 2
BUILD := build
CFLAGS_STRICT := -Wall -Wextra -Werror -pedantic -Wconversion -Wsign-conversion -Wshadow -Wcast-align
SRCS := $(wildcard src/*.c)
FUZZERS := fuzz_stream fuzz_unpack fuzz_decode fuzz_client
FUZZ_SMOKE_SECONDS ?= 12
FUZZ_SECONDS ?= 3600
SAN := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer

.PHONY: all build unit warnings sanitize fuzz-build fuzz-smoke fuzz-long cross size-check examples \
        pytest test bench clean format format-check

all: build

$(BUILD)/Makefile: CMakeLists.txt tests/CMakeLists.txt examples/CMakeLists.txt
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DPython3_EXECUTABLE=$(PYTHON) >/dev/null

build: $(BUILD)/Makefile
	cmake --build $(BUILD) -j$(JOBS)

unit: build
	cd $(BUILD) && ctest --output-on-failure

## gcc and clang, C99 and C11, every warning an error (compile only).
warnings:
	@for cc in gcc clang; do for std in c99 c11; do \
	  echo "warnings: $$cc -std=$$std"; \
	  for f in $(SRCS) tools/decode_driver.c tools/djir_decode.c examples/*.c; do \
	    $$cc -std=$$std $(CFLAGS_STRICT) -D_DEFAULT_SOURCE -Iinclude -Itools -c $$f -o /dev/null || exit 1; \
	  done; \
	  $$cc -std=$$std $(CFLAGS_STRICT) -DDJIR_CRC_SMALL_TABLES=1 -Iinclude -c src/djir_crc.c -o /dev/null || exit 1; \
	  $$cc -std=$$std $(CFLAGS_STRICT) -DDJIR_CRC_FAST=1 -Iinclude -c src/djir_crc.c -o /dev/null || exit 1; \
	done; done

## The whole C suite under AddressSanitizer + UndefinedBehaviorSanitizer (clang).
sanitize:
	cmake -S . -B $(BUILD)/asan -DCMAKE_BUILD_TYPE=Debug -DCMAKE_C_COMPILER=clang \
	  -DCMAKE_C_FLAGS="-O1 -g $(SAN)" -DCMAKE_EXE_LINKER_FLAGS="$(SAN)" -DDJIR_BUILD_EXAMPLES=OFF \
	  -DPython3_EXECUTABLE=$(PYTHON) >/dev/null
	cmake --build $(BUILD)/asan -j$(JOBS)
	cd $(BUILD)/asan && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 ctest --output-on-failure

## libFuzzer targets (clang); invariants in SECURITY.md.
FUZZ_CFLAGS := -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -Iinclude -Itools
fuzz-build: $(addprefix $(BUILD)/fuzz/,$(FUZZERS))
$(BUILD)/fuzz/%: fuzz/%.c $(SRCS) tools/decode_driver.c $(wildcard include/*.h) tools/decode_driver.h
	@mkdir -p $(BUILD)/fuzz
	clang $(FUZZ_CFLAGS) $< $(SRCS) $(if $(filter fuzz_decode,$*),tools/decode_driver.c,) -o $@

fuzz-smoke: fuzz-build
	@for f in $(FUZZERS); do \
	  mkdir -p $(BUILD)/fuzz/corpus-$$f; \
	  echo "fuzz smoke: $$f ($(FUZZ_SMOKE_SECONDS) s)"; \
	  $(BUILD)/fuzz/$$f -max_total_time=$(FUZZ_SMOKE_SECONDS) -max_len=2048 -print_final_stats=0 \
	    $(BUILD)/fuzz/corpus-$$f fuzz/seeds 2>$(BUILD)/fuzz/$$f.log || { tail -40 $(BUILD)/fuzz/$$f.log; exit 1; }; \
	  grep -E "Done [0-9]+ runs" $(BUILD)/fuzz/$$f.log | tail -1; \
	done

fuzz-long: fuzz-build
	@for f in $(FUZZERS); do \
	  mkdir -p $(BUILD)/fuzz/corpus-$$f; \
	  $(BUILD)/fuzz/$$f -max_total_time=$(FUZZ_SECONDS) -max_len=2048 -jobs=$(JOBS) -workers=$(JOBS) \
	    $(BUILD)/fuzz/corpus-$$f fuzz/seeds || exit 1; \
	done

## arm-none-eabi-gcc for Cortex-M0+ and Cortex-M4, -Os: size report and budgets.
cross:
	$(PYTHON) tools/size_report.py --check

examples: build
	$(PYTHON) -m pytest ../python/tests/c/test_examples.py -q

pytest: build
	$(PYTHON) -m pytest ../python/tests/c -q

test: warnings unit sanitize fuzz-smoke cross pytest
	@echo "c: all tests passed"

bench: build
	$(PYTHON) tools/bench.py

## clang-format (.clang-format at the repository root); tools/format_pending.txt lists the
## files not formatted yet.
format-check:
	sh tools/format_check.sh

format:
	clang-format -i --style=file $$(find src include tests tools examples fuzz -name '*.[ch]' | \
	  grep -vxF -f tools/format_pending.txt)

clean:
	rm -rf $(BUILD)
