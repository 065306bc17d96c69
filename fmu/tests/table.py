"""The table of docs/fmu.md: |K| and loss angle from both interfaces against
``hemopt dynstiff`` at the points of ``test_dynstiff.py``, as Markdown:

    target/python-venv/bin/python fmu/tests/table.py HEMOPT FMU
"""

import math
import pathlib
import sys
import tempfile

sys.path.insert(0, str(pathlib.Path(__file__).parent))

from fmpy import extract, read_model_description  # noqa: E402

import mount  # noqa: E402
from test_dynstiff import AMPLITUDES_MM, FMAX, FMIN, POINTS  # noqa: E402


def main():
    hemopt, path = sys.argv[1], sys.argv[2]
    fmu = mount.Fmu(path, extract(path), read_model_description(path))
    print(
        "| X (mm) | f (Hz) | dynstiff \\|K\\| (N/m) | loss (°) | CS \\|K\\| rel. | CS loss (rad) "
        "| ME \\|K\\| rel. | ME loss (rad) | ME−CS \\|K\\| rel. | ME−CS loss (rad) |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for a in AMPLITUDES_MM:
            for f, ref, _ in mount.dynstiff(hemopt, a, FMIN, FMAX, POINTS, pathlib.Path(tmp)):
                cs, _ = mount.cosim(fmu, f, a * 1e-3)
                me, _ = mount.model_exchange(fmu, f, a * 1e-3)
                row = [f"{a:g}", f"{f:.2f}", f"{abs(ref):.1f}", f"{math.degrees(mount.loss_angle(ref)):.3f}"]
                for k, r in ((cs, ref), (me, ref), (me, cs)):
                    dk, da, _ = mount.agree(k, r, 0)
                    row += [f"{dk:.1e}", f"{da:.1e}"]
                print("| " + " | ".join(row) + " |")


if __name__ == "__main__":
    main()
