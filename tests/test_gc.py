"""Fewer garbage collections inside the block, the collector as it was after."""

import gc

from rotorbeam._gc import YOUNG, few_collections


def test_few_collections_sets_and_restores_the_collector():
    before = gc.get_threshold()
    frozen = gc.get_freeze_count()
    with few_collections():
        assert gc.get_threshold() == (YOUNG, 10, 10)
        assert gc.get_freeze_count() > frozen  # what existed is out of reach
    assert gc.get_threshold() == before
    assert gc.get_freeze_count() == frozen


def test_few_collections_restores_after_an_error():
    before, frozen = gc.get_threshold(), gc.get_freeze_count()
    try:
        with few_collections():
            raise ValueError("boom")
    except ValueError:
        pass
    assert gc.get_threshold() == before and gc.get_freeze_count() == frozen
