"""The cell scenario's table: counts, reasons and latencies as the action result gives them."""

from types import SimpleNamespace

from orienter_nodes.orchestrator.scenarios.cell import summary_lines


def test_the_table_gives_totals_reasons_latencies_and_flags_double_reports():
    result = SimpleNamespace(fed=4, delivered=3, rejected=1, parts_per_minute=12.5,
                             wall_time=14.4, reject_reasons=['timeout'], reject_counts=[1],
                             stage_names=['sense', 'plan'], stage_p50=[0.05, 0.002],
                             stage_p99=[0.2, 0.01])
    once = {i: [object()] for i in range(4)}
    lines = summary_lines('pose', result, once)
    assert lines[0].startswith('  pose: 4 fed, 3 delivered (75.0 %), 1 rejected; 12.5 parts/min')
    assert '    rejected timeout: 1' in lines
    assert any(line.split()[:3] == ['sense', '0.050', '0.200'] for line in lines)
    assert not any('more than once' in line for line in lines)
    checked = {0: [SimpleNamespace(verified=True, verification='camera and registration mark: '
                                   'pose 1 of 4')],
               1: [SimpleNamespace(verified=False, verification='camera and registration mark')],
               2: [SimpleNamespace(verified=True, verification='ground truth (no mark): 0.1 mm')]}
    assert '    verified by camera and registration mark: 1, ground truth (no mark): 1' in \
        summary_lines('pose', result, checked)
    twice = {**once, 2: [object(), object()]}
    assert summary_lines('pose', result, twice)[-1] == '    parts reported more than once: [2]'
