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
