"""``pio pkg pack`` that validates library.json offline.

PlatformIO checks the manifest's ``license`` against the SPDX licence list, which it
downloads from the network each time; this machine (and CI) reaches only package
registries. The same list ships with ``packaging`` (PEP 639 support), so this wrapper hands
PlatformIO that list and runs its command unchanged: every other check is PlatformIO's own.

    .venv-firmware/bin/python tools/firmware/pio_pack.py c/ -o build/
"""

from __future__ import annotations

import sys

from packaging.licenses._spdx import LICENSES
from platformio.package.manifest import schema


def _spdx() -> dict[str, list[dict[str, str]]]:
    return {"licenses": [{"licenseId": item["id"]} for item in LICENSES.values()]}


schema.ManifestSchema.load_spdx_licenses = staticmethod(_spdx)  # type: ignore[method-assign]

if __name__ == "__main__":
    from platformio.__main__ import main

    sys.argv = ["pio", "pkg", "pack", *sys.argv[1:]]
    sys.exit(main())
