"""package.xml and setup.py against the code: every import has a depend, every node a script.

``rosdep install --from-paths .`` installs what package.xml declares, so an import without a
depend works on a developer's machine and fails on a freshly provisioned cell. The imports are
read with ``ast`` (lazy imports inside functions included) and nothing is imported, so this runs
without ROS.
"""

import ast
import pathlib
import sys
import xml.etree.ElementTree as ET

import pytest

REPO_ROOT = pathlib.Path(__file__).resolve().parents[1]
PACKAGE = 'orienter_nodes'

ROSDEP_KEYS = {
    'numpy': 'python3-numpy',
    'yaml': 'python3-yaml',
    'matplotlib': 'python3-matplotlib',
    'pymunk': 'python3-pymunk-pip',
    'ezdxf': 'python3-ezdxf-pip',
    'rosbags': 'python3-rosbags-pip',
    'mcap': 'python3-mcap-pip',
    'mcap_ros2': 'python3-mcap-ros2-support-pip',
    'foxglove': 'python3-foxglove-sdk-pip',
    'websockets': 'python3-websockets',
    'pytest': 'python3-pytest',
    'hypothesis': 'python3-hypothesis',
    'PIL': 'python3-pil',
}
"""Top-level import name -> rosdep key, for the Python libraries that are not ROS packages (a
ROS package's import name is its package name, e.g. ``rclpy``, ``std_msgs``)."""

PLUGIN_DEPENDS = {
    'python3-pytest-timeout': 'the timeout option of pytest.ini',
}
"""Test depends that no test imports: pytest plugins, with what uses them."""


def _manifest() -> ET.Element:
    return ET.parse(REPO_ROOT / 'package.xml').getroot()


def _depends(*tags: str) -> set[str]:
    root = _manifest()
    return {e.text.strip() for tag in tags for e in root.iter(tag)}


def _top_level_imports(files) -> dict[str, set[str]]:
    """{top-level module name: files that import it}, absolute imports only."""
    found: dict[str, set[str]] = {}
    for path in files:
        tree = ast.parse(path.read_text(), filename=str(path))
        for node in ast.walk(tree):
            if isinstance(node, ast.Import):
                names = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                names = [node.module]
            else:
                continue
            for name in names:
                found.setdefault(name.split('.')[0], set()).add(
                    str(path.relative_to(REPO_ROOT)))
    return found


def _third_party(imports: dict[str, set[str]], local=()) -> dict[str, set[str]]:
    return {name: files for name, files in imports.items()
            if name not in sys.stdlib_module_names and name != PACKAGE and name not in local}


def _rosdep_key(import_name: str) -> str:
    return ROSDEP_KEYS.get(import_name, import_name)


def _missing(imports: dict[str, set[str]], declared: set[str]) -> list[str]:
    return [f'{name} (imported by {", ".join(sorted(files)[:3])}): no depend '
            f"'{_rosdep_key(name)}' in package.xml; add it, and its rosdep key to ROSDEP_KEYS "
            'if it is not a ROS package'
            for name, files in sorted(imports.items()) if _rosdep_key(name) not in declared]


def _package_imports() -> dict[str, set[str]]:
    return _third_party(_top_level_imports(sorted((REPO_ROOT / PACKAGE).rglob('*.py'))))


def test_every_runtime_import_has_an_exec_depend():
    imports = _package_imports()
    assert 'rclpy' in imports and 'numpy' in imports      # the scan sees the package
    missing = _missing(imports, _depends('exec_depend', 'depend'))
    assert not missing, '\n'.join(missing)


def test_every_exec_depend_is_imported():
    imported = {_rosdep_key(name) for name in _package_imports()}
    assert sorted(_depends('exec_depend') - imported) == []


def test_every_test_import_has_a_depend():
    test_dir = REPO_ROOT / 'test'
    files = sorted(test_dir.rglob('*.py'))
    local = {path.stem for path in files}            # support.py, conftest.py, test modules
    imports = _third_party(_top_level_imports(files), local)
    declared = _depends('exec_depend', 'test_depend', 'depend')
    missing = _missing(imports, declared)
    assert not missing, '\n'.join(missing)
    imported = {_rosdep_key(name) for name in imports}
    assert sorted(_depends('test_depend') - imported - set(PLUGIN_DEPENDS)) == []


def _setup_call() -> ast.Call:
    tree = ast.parse((REPO_ROOT / 'setup.py').read_text())
    calls = [n for n in ast.walk(tree) if isinstance(n, ast.Call)
             and getattr(n.func, 'id', None) == 'setup']
    assert len(calls) == 1, 'setup.py must call setup() once'
    return calls[0]


def _console_scripts() -> dict[str, str]:
    """{script name: 'module:function'} of setup.py's entry points."""
    keywords = {k.arg: k.value for k in _setup_call().keywords}
    entry_points = ast.literal_eval(keywords['entry_points'])
    scripts = {}
    for spec in entry_points['console_scripts']:
        name, target = (part.strip() for part in spec.split('='))
        assert name not in scripts, f'console script {name} is declared twice'
        scripts[name] = target
    return scripts


def _defines_function(module: str, function: str) -> bool:
    path = REPO_ROOT / (module.replace('.', '/') + '.py')
    if not path.is_file():
        return False
    tree = ast.parse(path.read_text())
    return any(isinstance(n, ast.FunctionDef) and n.name == function for n in tree.body)


def test_every_console_script_names_an_existing_main():
    scripts = _console_scripts()
    assert {'orienter', 'orienter_cell'} <= set(scripts)
    broken = [f'{name} = {target}' for name, target in scripts.items()
              if not _defines_function(*target.split(':'))]
    assert broken == []


def test_every_node_module_has_its_console_script():
    """``nodes/<name>_node.py`` is started as ``<name>``, its ``main``, and nothing else is."""
    node_modules = sorted((REPO_ROOT / PACKAGE / 'nodes').glob('*_node.py'))
    assert node_modules
    expected = {path.stem[:-len('_node')]: f'{PACKAGE}.nodes.{path.stem}:main'
                for path in node_modules}
    scripts = _console_scripts()
    node_scripts = {name: target for name, target in scripts.items()
                    if target.startswith(f'{PACKAGE}.nodes.')}
    assert node_scripts == expected


@pytest.mark.parametrize('field', ['name', 'version'])
def test_setup_py_agrees_with_package_xml(field):
    tree = ast.parse((REPO_ROOT / 'setup.py').read_text())
    constants = {t.id: n.value.value for n in tree.body if isinstance(n, ast.Assign)
                 for t in n.targets if isinstance(t, ast.Name)
                 and isinstance(n.value, ast.Constant)}
    keywords = {k.arg: k.value for k in _setup_call().keywords}
    value = keywords[field]
    value = constants[value.id] if isinstance(value, ast.Name) else ast.literal_eval(value)
    assert value == _manifest().findtext(field).strip()
