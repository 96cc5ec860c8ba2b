"""The house rules hold: the import contracts of ``.importlinter`` (layers, a ROS-free core,
independent node and scenario modules, no import cycles inside a package), node modules that
stay thin (at most 200 lines, no loop over rounds or physics steps), and no test module imports
another."""

import ast
import pathlib
import re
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


NODES_DIR = REPO_ROOT / 'orienter_nodes' / 'nodes'
MAX_NODE_MODULE_LINES = 200
#: A call in a loop of a node module that names one of these words (``world.step``,
#: ``_start_round``, ``simulate``, ``run_rounds``) drives rounds or physics steps, which belong
#: in the core (``swarm.gathering``, ``sim.live``).
STEPPING_WORDS = re.compile(r'(^|_)(step|steps|round|rounds|simulate|tick|ticks)($|_)')


def _called_name(call: ast.Call) -> str:
    func = call.func
    return func.attr if isinstance(func, ast.Attribute) else getattr(func, 'id', '')


def stepping_loops(source: str) -> list[str]:
    """'line: name' of every call named by ``STEPPING_WORDS`` inside a ``for``/``while`` loop."""
    found = []
    for loop in ast.walk(ast.parse(source)):
        if isinstance(loop, (ast.For, ast.AsyncFor, ast.While)):
            for node in ast.walk(loop):
                if isinstance(node, ast.Call) and STEPPING_WORDS.search(_called_name(node)):
                    found.append(f'{node.lineno}: {_called_name(node)}')
    return found


def test_every_module_of_the_nodes_package_is_at_most_200_lines():
    sizes = {str(p.relative_to(REPO_ROOT)): len(p.read_text().splitlines())
             for p in sorted(NODES_DIR.rglob('*.py'))}
    assert len(sizes) >= 10
    too_long = {path: n for path, n in sizes.items() if n > MAX_NODE_MODULE_LINES}
    assert not too_long, f'node modules over {MAX_NODE_MODULE_LINES} lines: {too_long}'


def test_the_stepping_loop_check_finds_a_round_loop_and_a_physics_loop():
    assert stepping_loops('while not run.done:\n    run.step(intents)\n') == ['2: step']
    assert stepping_loops('for r in range(9):\n    self._start_round(r)\n') == \
        ['2: _start_round']
    assert stepping_loops('def f(run):\n    run.step({})\n    for v in x:\n        log(v)\n') == []


def test_no_node_module_loops_over_rounds_or_physics_steps():
    loops = {str(p.relative_to(REPO_ROOT)): stepping_loops(p.read_text())
             for p in sorted(NODES_DIR.rglob('*.py'))}
    assert not {path: found for path, found in loops.items() if found}


#: Files outside the repository that a citation must not send a reader to: the team's notes.
UNREACHABLE_REFERENCES = re.compile(r'\b(rao|hex)\.md\b|/shared/')


def unreachable_references(text: str) -> list[str]:
    """The lines of ``text`` that cite a file outside the repository."""
    return [line.strip() for line in text.splitlines() if UNREACHABLE_REFERENCES.search(line)]


def test_the_reference_check_finds_a_citation_of_a_digest():
    assert unreachable_references('x\n"""See rao.md E8."""\n') == ['"""See rao.md E8."""']
    assert unreachable_references('# hex.md Sec. V\n') == ['# hex.md Sec. V']
    assert unreachable_references('Rao 1993, Fig. 2.7; swarm/hex.py; docs/references.md') == []


def test_no_file_of_the_package_its_config_or_docs_cites_a_file_outside_the_repository():
    files = [REPO_ROOT / 'README.md', *sorted((REPO_ROOT / 'docs').rglob('*.md')),
             *sorted((REPO_ROOT / 'config').glob('*.yaml')),
             *sorted(p for p in (REPO_ROOT / 'orienter_nodes').rglob('*')
                     if p.suffix in ('.py', '.c', '.md', '.yaml'))]
    assert len(files) > 50
    found = {str(p.relative_to(REPO_ROOT)): unreachable_references(p.read_text())
             for p in files}
    assert not {path: lines for path, lines in found.items() if lines}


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
