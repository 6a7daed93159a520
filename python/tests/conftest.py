"""Fixtures the plot tests share."""
import pytest


@pytest.fixture
def every_sample():
    """Every sample drawn (no decimation), so that a line's points are the trace's; restored after."""
    import vservo.plot as vp
    old = vp.options.buckets, vp.options.path_points
    vp.options.buckets = vp.options.path_points = None
    yield
    vp.options.buckets, vp.options.path_points = old
