"""BicycleParameters reads what `bike params show --format bp-txt` writes.

`BrowserBenchmark.txt` here is bike's output for Browser's bench measurements:

    bike params show --bicycle tests/data/bicycleparameters/measured/raw/bicycles/Browser/RawData/BrowserMeasured.txt --format bp-txt --output tests/data/bicycleparameters/bp-txt/BrowserBenchmark.txt

This script lays it out as BicycleParameters expects (`<data>/bicycles/Browser/Parameters/`),
loads it with BicycleParameters' `Bicycle` (its own parser of `+/-` values) and writes what
BicycleParameters read, nominal values and standard deviations, to `read_back.json`; the
test `tests/reference/bench.rs` (`bicycleparameters_reads_bp_txt`) compares them with the file.
Run in the peer harness's venv:

    benches/peers/.venv/bin/python tests/data/bicycleparameters/bp-txt/read_back.py
"""

import json
import pathlib
import shutil
import tempfile

import bicycleparameters

HERE = pathlib.Path(__file__).parent

with tempfile.TemporaryDirectory() as tmp:
    folder = pathlib.Path(tmp) / "bicycles" / "Browser" / "Parameters"
    folder.mkdir(parents=True)
    shutil.copy(HERE / "BrowserBenchmark.txt", folder / "BrowserBenchmark.txt")
    bicycle = bicycleparameters.Bicycle("Browser", pathToData=tmp)
    read = {
        key: {"nominal": float(value.nominal_value), "std": float(value.std_dev)}
        for key, value in bicycle.parameters["Benchmark"].items()
    }

out = {
    "written_by": "tests/data/bicycleparameters/bp-txt/read_back.py",
    "bicycleparameters": bicycleparameters.__version__,
    "read": dict(sorted(read.items())),
}
(HERE / "read_back.json").write_text(json.dumps(out, indent=1) + "\n")
print(f"BicycleParameters {bicycleparameters.__version__} read {len(read)} parameters")
