"""tools/why_dropped.py: the closest approach between decisions, against dense sampling of each segment."""
import numpy as np
from conftest import load_tool


def test_segment_distance_matches_dense_sampling():
    tool = load_tool("why_dropped")
    rng = np.random.default_rng(0)
    a, b = rng.normal(size=(200, 3)), rng.normal(size=(200, 3))
    b[:5] = a[:5]  # a point, not a segment
    t = np.linspace(0.0, 1.0, 20001)[None, :, None]
    dense = np.linalg.norm(a[:, None] + t * (b - a)[:, None], axis=2).min(1)
    got = tool.segment_distance(a, b)
    np.testing.assert_allclose(got, dense, atol=1e-6)
    # a segment passing the origin at its middle: the end points alone are far off
    assert tool.segment_distance(np.array([[-1.0, 0.02, 0.0]]), np.array([[1.0, 0.02, 0.0]]))[0] < 0.0201
