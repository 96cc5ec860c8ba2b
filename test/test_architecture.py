"""The import contracts of ``.importlinter`` hold: layers, a ROS-free core, independent node and
scenario modules, no import cycles inside a package; and no test module imports another."""

import ast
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


def imported_test_modules(path: pathlib.Path, test_modules: set[str]) -> list[tuple[int, str]]:
    """(line, module) of every import in ``path`` of one of ``test_modules`` (top-level names),
    whether by ``import``, ``from ... import`` or ``pytest_plugins``."""
    found = []
    for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
        if isinstance(node, ast.Import):
            names = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            names = [node.module]
        elif isinstance(node, ast.Assign) and any(
                isinstance(t, ast.Name) and t.id == 'pytest_plugins' for t in node.targets):
            names = [c.value for c in ast.walk(node.value)
                     if isinstance(c, ast.Constant) and isinstance(c.value, str)]
        else:
            continue
        found += [(node.lineno, name) for name in names if name.split('.')[0] in test_modules]
    return found


def test_no_test_module_imports_another():
    """A test module imported by another runs its tests twice, drags its fixtures along and
    breaks when it is renamed: shared helpers live in modules that are not tests."""
    tests = sorted((REPO_ROOT / 'test').glob('test_*.py'))
    names = {path.stem for path in tests}
    offences = [f'test/{path.name}:{line} imports {module}'
                for path in tests for line, module in imported_test_modules(path, names)]
    assert not offences, (
        'test modules import other test modules:\n  ' + '\n  '.join(offences)
        + '\nMove what they share to test/support.py, test/strategies.py, '
        'test/node_clients.py or a fixture in test/conftest.py.')
