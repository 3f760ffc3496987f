# ESP-IDF component manifest (IDF Component Manager). The component is this directory:
# CMakeLists.txt registers src/*.c and include/ when ESP-IDF includes it (ESP_PLATFORM).
# Use it from a project's main/idf_component.yml, e.g. from a checkout:
#   dependencies:
#     djir:
#       path: /path/to/djir/c
# Checked here with `compote component pack` (docs/firmware.md).
version: "0.1.0"
description: "DJI R SDK protocol (DJI RS-series gimbals over CAN) in C99: packets, CRCs, reassembly, commands, a client. Not affiliated with DJI."
url: "https://github.com/djir/djir"
repository: "https://github.com/djir/djir.git"
documentation: "https://github.com/djir/djir/blob/main/docs/firmware.md"
issues: "https://github.com/djir/djir/issues"
license: "MIT"
tags:
  - can
  - twai
  - gimbal
  - dji
dependencies:
  idf: ">=4.4"
files:
  exclude:
    - "build/**/*"
    - "tests/**/*"
    - "fuzz/**/*"
    - "tools/**/*"
    - "examples/*.c"
    - "examples/*.h"
    - "examples/CMakeLists.txt"
    - "examples/arduino/**/*"
    - "examples/stm32/**/*"
    - "examples/firmware-stubs/**/*"
    - "library.json"
    - "Makefile"
    - "SECURITY.md"
