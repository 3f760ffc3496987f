"""Lay out libdjir as an Arduino library (the 1.5 format: library.properties, src/,
examples/) from c/, without keeping a second copy of the sources in the repository.

    python tools/firmware/make_arduino_library.py [OUT_DIR]     # default build/arduino

writes OUT_DIR/djir/ and OUT_DIR/djir-<version>.zip, which the Arduino IDE installs with
Sketch > Include Library > Add .ZIP Library and arduino-cli with
`arduino-cli lib install --zip-path`. src/ holds c/src/*.c and c/include/*.h, examples/
the sketches of c/examples/arduino/, and the version is c/library.json's.
"""

from __future__ import annotations

import json
import shutil
import sys
import zipfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
C = REPO / "c"

PARAGRAPH = (
    "Packets, both CRCs, reassembly, every command, reply and push, and a client with a pending-reply table, "
    "in C99 without heap or I/O of its own. Hand it frames from your CAN driver: ESP32 TWAI, MCP2515 over SPI, "
    "... Examples: ESP32 TWAI, MCP2515 (needs the autowp-mcp2515 library)."
)
PROPERTIES = (
    "name=djir\n"
    "version={version}\n"
    "author=djir developers\n"
    "maintainer=djir developers\n"
    "sentence=DJI R SDK protocol for DJI RS-series gimbals over CAN (not affiliated with DJI).\n"
    f"paragraph={PARAGRAPH}\n"
    "category=Communication\n"
    "url={url}\n"
    "architectures=*\n"
    "includes=djir.h\n"
    "license=MIT\n"
)


def build(out: Path) -> Path:
    manifest = json.loads((C / "library.json").read_text())
    version = manifest["version"]
    lib = out / "djir"
    if lib.exists():
        shutil.rmtree(lib)
    (lib / "src").mkdir(parents=True)
    for f in sorted((C / "src").glob("*.c")) + sorted((C / "include").glob("*.h")):
        shutil.copy2(f, lib / "src" / f.name)
    shutil.copytree(C / "examples" / "arduino", lib / "examples")
    shutil.copy2(C / "LICENSE", lib / "LICENSE")
    (lib / "library.properties").write_text(PROPERTIES.format(version=version, url=manifest["homepage"]))
    (lib / "README.md").write_text(
        "# djir for Arduino\n\nlibdjir, the C99 DJI R SDK library, as an Arduino library. "
        "Generated from the djir repository's c/ by tools/firmware/make_arduino_library.py; "
        "documentation: docs/c.md and docs/firmware.md there.\n"
    )
    archive = out / f"djir-{version}.zip"
    with zipfile.ZipFile(archive, "w", zipfile.ZIP_DEFLATED) as z:
        for f in sorted(lib.rglob("*")):
            if f.is_file():
                z.write(f, f.relative_to(out).as_posix())
    return lib


if __name__ == "__main__":
    dest = Path(sys.argv[1]) if len(sys.argv) > 1 else REPO / "build" / "arduino"
    print(build(dest))
