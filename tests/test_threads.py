"""BLAS limited to one thread inside the analyses, once however deep the calls nest."""

import threadpoolctl

from rotorbeam._threads import single_blas_thread


def _blas_threads() -> set[int]:
    return {
        pool["num_threads"]
        for pool in threadpoolctl.threadpool_info()
        if pool["user_api"] == "blas"
    }


def test_nested_calls_keep_one_thread_and_restore_the_outer_setting():
    before = _blas_threads()
    seen = []

    @single_blas_thread
    def inner():
        seen.append(("inner", _blas_threads()))

    @single_blas_thread
    def outer():
        seen.append(("outer", _blas_threads()))
        inner()
        seen.append(("after inner", _blas_threads()))  # the inner call did not restore it

    outer()
    assert seen == [("outer", {1}), ("inner", {1}), ("after inner", {1})]
    assert _blas_threads() == before
    inner()  # a later call on its own limits again and restores again
    assert seen[-1] == ("inner", {1}) and _blas_threads() == before


def test_an_error_inside_leaves_the_next_call_limited():
    @single_blas_thread
    def failing():
        raise ValueError("boom")

    @single_blas_thread
    def probe():
        return _blas_threads()

    try:
        failing()
    except ValueError:
        pass
    assert probe() == {1}


def test_nested_calls_set_the_limit_once(monkeypatch):
    import rotorbeam._threads as threads

    @single_blas_thread
    def inner():
        return None

    @single_blas_thread
    def outer():
        inner()
        inner()

    inner()  # the controller is found
    limits = []
    real = threads._controller

    class Counting:
        def limit(self, **options):
            limits.append(options)
            return real.limit(**options)

    monkeypatch.setattr(threads, "_controller", Counting())
    outer()
    assert limits == [{"limits": 1, "user_api": "blas"}]


def test_a_call_gives_each_warning_once_at_the_callers_line():
    import warnings

    from rotorbeam.errors import RotorbeamWarning

    @single_blas_thread
    def inner(k):
        warnings.warn("the same trouble", RotorbeamWarning, stacklevel=2)
        warnings.warn(f"trouble number {k}", RotorbeamWarning, stacklevel=2)

    @single_blas_thread
    def outer():
        for k in range(3):
            for _ in range(100):
                inner(k)

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        outer()  # one call: 600 warnings inside, 4 different messages
    assert [str(w.message) for w in caught] == [
        "the same trouble",
        "trouble number 0",
        "trouble number 1",
        "trouble number 2",
    ]
    assert {w.filename for w in caught} == {__file__}  # this line, not the library's
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        outer()
        outer()  # once per call
    assert len(caught) == 8


def test_table_range_warnings_of_one_call_merge_and_name_the_speeds():
    import math
    import warnings

    import rotorbeam as rb

    from conftest import EXAMPLES

    rotor = rb.load_model(EXAMPLES / "journal_bearing_compressor.toml")
    speeds = rotor.bearings[0].speeds
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        rb.whirl_frequencies(rotor, 100.0, count=2)  # below both tables (from 2000 rpm)
        rb.whirl_frequencies(rotor, 1600.0, count=2)  # above them (to 14000 rpm)
    messages = [str(w.message) for w in caught if "coefficient table" in str(w.message)]
    assert len(messages) == 4, messages  # one per bearing and call
    assert messages[0] == (
        f"DE journal: spin speeds outside its coefficient table ({speeds[0]:.6g} to "
        f"{speeds[-1]:.6g} rad/s) were used (100 rad/s below it); the end rows are held there"
    )
    assert "(1600 rad/s above it)" in messages[2]
    assert {w.filename for w in caught} == {__file__}
    assert math.isclose(speeds[0], 2000 * math.pi / 30, rel_tol=1e-8)
