"""libdjir in the firmware ecosystems (docs/firmware.md): the PlatformIO and ESP-IDF
component manifests pass their own tools' validation (PlatformIO's `pio pkg pack`, the IDF
Component Manager's `compote component pack`, both from PyPI in .venv-firmware), the Arduino
library layout generated from c/ builds with Debian's arduino-builder and avr-gcc for an
Uno, the STM32 HAL examples cross-compile and link for Cortex-M4 with arm-none-eabi-gcc
(against the stand-in HAL headers of c/examples/firmware-stubs: ST's own are not on any
registry reachable here), and the ESP-IDF and Arduino examples compile against their
stand-ins."""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import sys
import tarfile
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[3]
C = REPO / "c"
FWVENV = REPO / ".venv-firmware" / "bin"
STUBS = C / "examples" / "firmware-stubs"
#: Every firmware file docs/firmware.md shows; each is built or validated below.
FIRMWARE_FILES = [
    "c/idf_component.yml",
    "c/library.json",
    "c/examples/esp-idf/twai_gimbal/main/twai_gimbal.c",
    "c/examples/esp-idf/twai_gimbal/main/idf_component.yml",
    "c/examples/arduino/TwaiGimbal/TwaiGimbal.ino",
    "c/examples/arduino/Mcp2515Gimbal/Mcp2515Gimbal.ino",
    "c/examples/arduino/FramePrint/FramePrint.ino",
    "c/examples/stm32/bxcan_gimbal.c",
    "c/examples/stm32/fdcan_gimbal.c",
]
CFLAGS = ["-Wall", "-Wextra", "-Werror", "-pedantic", "-Wconversion", "-Wsign-conversion", "-Wshadow"]


def _need(path: Path | str, how: str) -> str:
    found = str(path) if Path(path).exists() else shutil.which(str(path))
    if not found:
        pytest.fail(f"{path} is missing ({how})")
    return found


def _version_of_cmake() -> str:
    m = re.search(r"project\(djir VERSION (\S+)", (C / "CMakeLists.txt").read_text())
    assert m
    return m.group(1)


def test_firmware_files_exist() -> None:
    assert all((REPO / f).is_file() for f in FIRMWARE_FILES)


def test_every_manifest_carries_the_same_version() -> None:
    versions = {
        "c/CMakeLists.txt": _version_of_cmake(),
        "c/library.json": json.loads((C / "library.json").read_text())["version"],
        "c/idf_component.yml": re.search(r'^version: "(\S+)"', (C / "idf_component.yml").read_text(), re.M).group(1),  # type: ignore[union-attr]
        "python/pyproject.toml": re.search(
            r'^version = "(\S+)"', (REPO / "python" / "pyproject.toml").read_text(), re.M
        ).group(1),  # type: ignore[union-attr]
    }
    assert len(set(versions.values())) == 1, versions
    assert (C / "LICENSE").read_bytes() == (REPO / "LICENSE").read_bytes()


def test_platformio_library_json_packs(tmp_path: Path) -> None:
    py = _need(FWVENV / "python", "make firmware-tools installs it")
    r = subprocess.run(
        [py, str(REPO / "tools" / "firmware" / "pio_pack.py"), str(C), "-o", str(tmp_path)],
        capture_output=True,
        text=True,
        timeout=180,
        cwd=tmp_path,
    )
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    (archive,) = tmp_path.glob("djir-*.tar.gz")
    with tarfile.open(archive) as t:
        names = set(t.getnames())
    assert {"library.json", "LICENSE", "include/djir.h", "src/djir_client.c"} <= names
    assert "examples/arduino/Mcp2515Gimbal/Mcp2515Gimbal.ino" in names
    assert not [n for n in names if n.startswith(("tests/", "fuzz/", "tools/", "build/", "examples/firmware-stubs"))]


def test_esp_idf_component_packs(tmp_path: Path) -> None:
    compote = _need(FWVENV / "compote", "make firmware-tools installs it")
    before = subprocess.run(["git", "status", "--porcelain", "c"], cwd=REPO, capture_output=True, text=True).stdout
    r = subprocess.run(
        [compote, "component", "pack", "--name", "djir", "--dest-dir", str(tmp_path)],
        capture_output=True,
        text=True,
        timeout=180,
        cwd=C,
    )
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    (archive,) = tmp_path.glob("djir_*.tgz")
    with tarfile.open(archive) as t:
        names = {n.removeprefix("./") for n in t.getnames()}
    assert {"idf_component.yml", "CMakeLists.txt", "LICENSE", "include/djir.h", "src/djir_client.c"} <= names
    assert "examples/esp-idf/twai_gimbal/main/twai_gimbal.c" in names
    assert not [n for n in names if n.startswith(("tests/", "fuzz/", "tools/", "build/", "examples/arduino"))]
    after = subprocess.run(["git", "status", "--porcelain", "c"], cwd=REPO, capture_output=True, text=True).stdout
    assert after == before, "packing left files in c/"


def test_cmake_registers_the_idf_component(tmp_path: Path) -> None:
    """Under ESP-IDF (ESP_PLATFORM), c/CMakeLists.txt only registers src/*.c and include/."""
    script = tmp_path / "idf.cmake"
    script.write_text(
        'function(idf_component_register)\n  message(STATUS "REGISTER ${ARGN}")\nendfunction()\n'
        f'set(ESP_PLATFORM 1)\ninclude("{C / "CMakeLists.txt"}")\nmessage(STATUS "AFTER")\n'
    )
    r = subprocess.run(["cmake", "-P", str(script)], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    line = next(ln for ln in r.stdout.splitlines() if "REGISTER" in ln)
    srcs = sorted(Path(p).name for p in line.split(";") if p.endswith(".c"))
    assert srcs == sorted(p.name for p in (C / "src").glob("*.c"))
    assert line.rstrip().endswith("INCLUDE_DIRS;include") or "INCLUDE_DIRS;include" in line
    assert "AFTER" in r.stdout


def test_arduino_library_builds_for_an_uno(tmp_path: Path) -> None:
    builder = _need("arduino-builder", "tools/install-system-deps.sh installs it")
    r = subprocess.run(
        [sys.executable, str(REPO / "tools" / "firmware" / "make_arduino_library.py"), str(tmp_path / "libs")],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert r.returncode == 0, r.stderr
    lib = tmp_path / "libs" / "djir"
    props = dict(line.split("=", 1) for line in (lib / "library.properties").read_text().splitlines() if line)
    for key in ("name", "version", "author", "maintainer", "sentence", "paragraph", "category", "url", "architectures"):
        assert props.get(key), key
    assert props["category"] in ("Communication", "Device Control", "Other")
    assert props["version"] == _version_of_cmake()
    for f in [*(C / "src").glob("*.c"), *(C / "include").glob("*.h")]:
        assert (lib / "src" / f.name).read_bytes() == f.read_bytes()
    assert (tmp_path / "libs" / f"djir-{props['version']}.zip").exists()
    sketch = tmp_path / "FramePrint" / "FramePrint.ino"
    sketch.parent.mkdir()
    shutil.copy(lib / "examples" / "FramePrint" / "FramePrint.ino", sketch)
    (tmp_path / "build").mkdir()
    r = subprocess.run(
        [builder, "-compile", "-hardware", "/usr/share/arduino/hardware", "-hardware", "/usr/share/arduino-builder",
         "-tools", "/usr/bin", "-libraries", str(tmp_path / "libs"), "-fqbn", "arduino:avr:uno",
         "-build-path", str(tmp_path / "build"), "-warnings", "all",
         # Debian's AVR core (1.8.7 with avr-libc 2.0) misses DECIMAL_DIG in its own WString.cpp
         "-prefs=compiler.cpp.extra_flags=-DDECIMAL_DIG=17", str(sketch)],
        capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    assert not [ln for ln in (r.stdout + r.stderr).splitlines() if "djir" in ln and "warning" in ln]
    flash = int(re.search(r"Sketch uses (\d+) bytes", r.stdout).group(1))  # type: ignore[union-attr]
    ram = int(re.search(r"Global variables use (\d+) bytes", r.stdout).group(1))  # type: ignore[union-attr]
    print(f"Arduino Uno, FramePrint + libdjir: {flash} B flash, {ram} B RAM")
    assert flash < 8 * 1024 and ram < 512


@pytest.mark.parametrize(("example", "hal"), [("bxcan_gimbal", "HAL_CAN"), ("fdcan_gimbal", "HAL_FDCAN")])
def test_stm32_hal_examples_cross_compile_and_link(tmp_path: Path, example: str, hal: str) -> None:
    gcc = _need("arm-none-eabi-gcc", "tools/install-system-deps.sh installs it")
    stub_impl = tmp_path / "hal_stub.c"
    header = "stm32f4xx_hal.h" if hal == "HAL_CAN" else "stm32g4xx_hal.h"
    # Link-only stand-ins: every HAL function the example calls returns HAL_OK / 0.
    text = (STUBS / "stm32" / header).read_text()
    protos = re.findall(r"^(HAL_StatusTypeDef|uint32_t) (HAL_\w+)\(([^;]*)\);", text, re.M | re.S)
    body = "".join(f"{ret} {name}({args}) {{ return 0; }}\n" for ret, name, args in protos)
    stub_impl.write_text(
        f'#include "{header}"\n#pragma GCC diagnostic ignored "-Wunused-parameter"\n'
        f"uint32_t HAL_GetTick(void) {{ return 0; }}\n{body}"
        "int gimbal_init(void *); void gimbal_step(void);\n"
        "int main(void) { gimbal_init((void *)0); for (;;) { gimbal_step(); } }\n"
    )
    elf = tmp_path / f"{example}.elf"
    flags = ["-std=c99", "-Os", "-mthumb", "-mcpu=cortex-m4", "-mfloat-abi=hard", "-mfpu=fpv4-sp-d16",
             "-ffunction-sections", "-fdata-sections", "-DDJIR_NO_DOUBLE",
             f"-I{STUBS / 'stm32'}", f"-I{C / 'include'}"]  # fmt: skip
    r = subprocess.run(
        [gcc, *flags, *CFLAGS, "-c", str(C / "examples" / "stm32" / f"{example}.c"), "-o", str(tmp_path / "ex.o")],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert r.returncode == 0, r.stderr
    r = subprocess.run(
        [gcc, *flags, "-Wno-unused-parameter", str(tmp_path / "ex.o"), str(stub_impl),
         *map(str, (C / "src").glob("*.c")), "--specs=nano.specs", "--specs=nosys.specs", "-Wl,--gc-sections",
         "-o", str(elf)],
        capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    assert r.returncode == 0, r.stderr
    syms = subprocess.run(["arm-none-eabi-nm", str(elf)], capture_output=True, text=True, check=True).stdout
    assert "djir_client_on_frame" in syms and "djir_crc32" in syms
    assert "__aeabi_d" not in syms, "DJIR_NO_DOUBLE build pulled soft-float"
    size = subprocess.run(["arm-none-eabi-size", "-B", str(elf)], capture_output=True, text=True, check=True).stdout
    print(f"{example} (Cortex-M4, -Os, with stand-in HAL):\n{size}")


def test_esp_idf_and_arduino_examples_compile_against_stand_ins() -> None:
    for cmd in (
        ["gcc", "-std=gnu17", *[f for f in CFLAGS if f != "-pedantic"], f"-I{STUBS / 'esp-idf'}",
         f"-I{C / 'include'}", "-fsyntax-only",
         str(C / "examples" / "esp-idf" / "twai_gimbal" / "main" / "twai_gimbal.c")],
        ["g++", "-std=gnu++17", "-Wall", "-Wextra", "-Werror", "-fsyntax-only", "-x", "c++", "-include", "Arduino.h",
         f"-I{STUBS / 'arduino'}", f"-I{STUBS / 'esp-idf'}", f"-I{C / 'include'}",
         str(C / "examples" / "arduino" / "TwaiGimbal" / "TwaiGimbal.ino")],
        ["g++", "-std=gnu++17", "-Wall", "-Wextra", "-Werror", "-fsyntax-only", "-x", "c++", "-include", "Arduino.h",
         f"-I{STUBS / 'arduino'}", f"-I{C / 'include'}",
         str(C / "examples" / "arduino" / "Mcp2515Gimbal" / "Mcp2515Gimbal.ino")],
    ):  # fmt: skip
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
        assert r.returncode == 0, " ".join(cmd) + "\n" + r.stderr
