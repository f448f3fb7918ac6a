"""Writes egui's two default fonts without what its text stack never reads.

    pip install fonttools
    python3 assets/fonts/slim_fonts.py ~/.cargo/registry/src/*/epaint_default_fonts-0.37.0/fonts
    python3 assets/fonts/slim_fonts.py   # the committed fonts again, in place (idempotent)

Every glyph, its outline, metrics and the layout tables (GSUB, GPOS) stay as they are: egui
(skrifa, harfrust) draws the same pixels. What goes is what Windows' GDI or PostScript printers
read: the device metrics (hdmx, VDMX), the glyph names (post format 3 keeps its header),
ttfautohint's record of its options (TTFA) and the empty signature (DSIG): 60 kB of raw bytes and
35 kB gzipped of the web bundle. And, since the app draws its fonts unhinted (src/app/fonts.rs),
the TrueType hinting: the programs (fpgm, prep, cvt, LTSH) and each glyph's instructions.

The Ubuntu Font Licence asks a modified version that is not substantially changed to keep the
original's name with "derivative <name of the new work>" appended, so the Ubuntu font is renamed;
Hack's licences (MIT, Bitstream Vera) ask only that the name not contain "Bitstream" or "Vera".
"""

import sys
from pathlib import Path

from fontTools.ttLib import TTFont

UNREAD_TABLES = ["hdmx", "VDMX", "TTFA", "DSIG", "fpgm", "prep", "cvt ", "LTSH"]


def slim(source: Path, target: Path, rename: dict[int, str]) -> None:
    font = TTFont(source)
    for tag in UNREAD_TABLES:
        if tag in font:
            del font[tag]
    # The glyphs' hinting instructions (unread: the app draws unhinted).
    glyf = font["glyf"]
    for name in glyf.keys():
        glyf[name].removeHinting()
    if "maxp" in font:
        maxp = font["maxp"]
        for field in ("maxStorage", "maxFunctionDefs", "maxInstructionDefs", "maxStackElements", "maxSizeOfInstructions", "maxTwilightPoints"):
            if hasattr(maxp, field):
                setattr(maxp, field, 0)
    font["post"].formatType = 3.0
    for record in font["name"].names:
        if record.nameID in rename:
            record.string = rename[record.nameID]
    font.save(target)


def main() -> None:
    here = Path(__file__).parent
    if len(sys.argv) < 2:
        for name in ["Ubuntu-Light-derivative.ttf", "Hack-Regular.ttf", "DejaVuSansMono-math.ttf"]:
            slim(here / name, here / name, {})
        return
    source = Path(sys.argv[1])
    derivative = "derivative Jacobian Lab"
    slim(
        source / "Ubuntu-Light.ttf",
        here / "Ubuntu-Light-derivative.ttf",
        {
            1: f"Ubuntu Light {derivative}",
            3: "0.83;DAMA;Ubuntu-Light-derivative-JacobianLab",
            4: f"Ubuntu Light {derivative}",
            6: "Ubuntu-Light-derivative-JacobianLab",
            16: f"Ubuntu {derivative}",
        },
    )
    slim(source / "Hack-Regular.ttf", here / "Hack-Regular.ttf", {})


if __name__ == "__main__":
    main()
