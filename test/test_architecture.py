"""The import contracts of ``.importlinter`` hold: layers, a ROS-free core, independent node and
scenario modules, no import cycles inside a package."""

import pathlib
import subprocess
import sys

REPO_ROOT = pathlib.Path(__file__).resolve().parents[1]
LINT_IMPORTS = pathlib.Path(sys.executable).with_name('lint-imports')


def test_every_import_contract_is_kept():
    result = subprocess.run(
        [str(LINT_IMPORTS), '--config', str(REPO_ROOT / '.importlinter'), '--no-cache',
         '--no-logo'],
        cwd=REPO_ROOT, capture_output=True, text=True, timeout=120)
    report = result.stdout + result.stderr
    assert result.returncode == 0, report
    contracts = (REPO_ROOT / '.importlinter').read_text().count('[importlinter:contract:')
    assert f'Contracts: {contracts} kept, 0 broken.' in report, report
