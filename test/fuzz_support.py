"""What the fuzz suites (test/test_fuzz_*.py) share: hypothesis settings that make CI
reproducible, a count of the cases each property ran, and the check that an error is one line.

Every property is run through :func:`run_property`: it counts the cases, prints
``fuzz <name>: <n> cases`` (outside pytest's capture, so a plain run shows it) and records
the count as a junit property. ``derandomize=True`` makes the cases the same on every run;
``database=None`` keeps no example database in the checkout; ``deadline=None`` because a
loaded 2-core machine makes per-case times meaningless. A suite's inverted case runs the same
property on a deliberately broken target through :func:`property_fails`, which must fail.
"""
from __future__ import annotations

import functools
from typing import Any, Callable

from hypothesis import HealthCheck, Phase, settings

FUZZ_HEALTH = [HealthCheck.too_slow, HealthCheck.data_too_large, HealthCheck.filter_too_much,
               HealthCheck.function_scoped_fixture]


def fuzz_settings(max_examples: int, shrink: bool = True) -> settings:
    """Reproducible settings; ``shrink=False`` for inverted cases (a failure is expected: its
    smallest example is not needed, and shrinking would only cost time)."""
    phases = (Phase.explicit, Phase.generate, Phase.shrink) if shrink else (Phase.explicit, Phase.generate)
    return settings(max_examples=max_examples, deadline=None, derandomize=True, database=None,
                    suppress_health_check=FUZZ_HEALTH, phases=phases, print_blob=False)


class CaseCounter:
    """Counts the calls of the property it wraps (explicit examples included)."""

    def __init__(self) -> None:
        self.cases = 0

    def __call__(self, check: Callable[..., Any]) -> Callable[..., Any]:
        @functools.wraps(check)   # hypothesis reads the wrapped signature
        def counted(*args: Any, **kwargs: Any) -> Any:
            self.cases += 1
            return check(*args, **kwargs)
        return counted


def run_property(name: str, test: Callable[[], None], counter: CaseCounter, request: Any,
                 minimum: int = 10) -> int:
    """Run the hypothesis-decorated ``test``; print and record how many cases it ran."""
    test()
    line = f'fuzz {name}: {counter.cases} cases'
    capman = request.config.pluginmanager.getplugin('capturemanager')
    if capman is not None:
        with capman.global_and_fixture_disabled():
            print(f'\n{line}', flush=True)
    else:  # pragma: no cover - pytest without its capture plugin
        print(line, flush=True)
    request.node.user_properties.append((f'fuzz_cases_{name}', counter.cases))
    assert counter.cases >= minimum, f'{line}: fewer than {minimum}'
    return counter.cases


def property_fails(test: Callable[[], None]) -> BaseException:
    """Run an inverted case: the property on a broken target must fail; the failure it raised."""
    try:
        test()
    except BaseException as error:  # noqa: BLE001 - any failure of the property is what is wanted
        if isinstance(error, (KeyboardInterrupt, SystemExit)):
            raise
        return error
    raise AssertionError('the property passed on a deliberately broken target: it checks nothing')


def one_line(text: str, what: str = 'error') -> str:
    """``text`` if it is one non-empty line (no line break), else an AssertionError."""
    assert text and text.strip(), f'{what}: empty'
    assert '\n' not in text and '\r' not in text, f'{what} is not one line: {text!r}'
    return text
