"""vbi._memo.ArrayMemo: equal array inputs give the kept (read-only) result; bounds hold."""

import numpy as np
import pytest

from vbi._memo import ArrayMemo


def test_equal_arrays_share_one_result_and_different_ones_do_not():
    calls = []

    def square(a, k):
        calls.append(1)
        return a * a + k

    memo = ArrayMemo(square, maxsize=2)
    a = np.arange(4.0)
    first = memo(a, 1)
    assert memo(a.copy(), 1) is first and len(calls) == 1  # equal bytes: kept
    assert not first.flags.writeable
    assert memo(a.astype(np.float32), 1) is not first  # another dtype is another input
    assert memo(a, 2)[0] == 2 and len(calls) == 3
    assert memo.hits == 1 and memo.misses == 3 and len(memo) == 2  # maxsize 2: the oldest dropped
    assert np.array_equal(a, np.arange(4.0))  # the input is not changed


def test_the_byte_budget_and_bad_sizes():
    memo = ArrayMemo(lambda n: np.zeros(n), maxsize=8, max_bytes=800)
    memo(50), memo(40)  # 400 + 320 bytes
    assert len(memo) == 2
    memo(30)  # 240 more: over 800, the oldest goes
    assert len(memo) == 2
    memo(200)  # 1600 bytes alone: returned, not kept
    assert len(memo) == 2
    memo.cache_clear()
    assert len(memo) == 0 and memo.hits == memo.misses == 0
    with pytest.raises(ValueError, match="maxsize"):
        ArrayMemo(abs, maxsize=0)
    with pytest.raises(ValueError, match="max_bytes"):
        ArrayMemo(abs, maxsize=1, max_bytes=-5)
