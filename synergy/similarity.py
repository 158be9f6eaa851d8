"""Step 2 of Algorithm 1: the similarity of the muscles' dynamics (Equation 3) and its distance.

Each muscle's length is min-max normalized over the whole rollout, the rollout is cut into
``N = N_s // L`` segments of ``L`` frames, and ``R_ij`` is the mean over segments of the
(non-centred) cosine similarity of the two muscles' normalized lengths. Distance
``D = max(1 - R, 0)`` with a zero diagonal. ``kind="pearson"`` (not the paper's) centres each
segment first; see :func:`similarity_matrix` and docs/dynsyn_representation.md for what it changes.

* *Normalization.* Min-max per muscle over all frames, as upstream; a constant muscle (zero
  span) normalizes to 0 and then has similarity 0 with every muscle. A segment in which a
  normalized length is all zero contributes similarity 0 (upstream's ``+eps`` in the denominator
  gives the same).
* *Segments.* ``L = 100`` frames, as upstream (5 000 segments of 100 frames at ``N_s = 5e5``);
  trailing frames that do not fill a segment are not used.

The computation of ``R``: the cosine of two segments is the dot product of the segments scaled
to unit norm, so ``sum_k cos_k = X^T X`` where ``X`` is the whole normalized rollout with each
muscle's column scaled to unit norm within each segment. One matrix product per chunk of
segments, accumulated in float64.
"""
from __future__ import annotations

import math

import numpy as np

from synergy.parameters import SEGMENT_LENGTH

SIMILARITIES = {
    "cosine": "mean over segments of the non-centred cosine similarity (Equation 3)",
    "pearson": "mean over segments of the Pearson correlation (cosine of the segment-centred lengths)",
}


def check_similarity(kind: str) -> None:
    """Raise ``ValueError`` naming the choices unless ``kind`` is a key of :data:`SIMILARITIES`."""
    if kind not in SIMILARITIES:
        raise ValueError(f"unknown similarity {kind!r}; choose one of: {', '.join(SIMILARITIES)}")


def similarity_matrix(
    lengths: np.ndarray, segment_length: int = SEGMENT_LENGTH, chunk_segments: int = 64, *, kind: str = "cosine",
) -> np.ndarray:
    """Equation 3: mean over segments of the cosine similarity of min-max normalized lengths.

    ``lengths`` is ``(frames, n_muscles)``; only the first ``(frames // segment_length) *
    segment_length`` frames are used. Returns the float64 ``(n_muscles, n_muscles)`` matrix.

    ``kind="pearson"`` centres each muscle's normalized length within each segment before the
    cosine (the segment's Pearson correlation). The non-centred cosine of Equation 3 rates two
    muscles alike whenever both sit near the same end of their range, even if they never move
    together; the centred one compares only how the lengths change. A muscle that does not move
    within a segment contributes 0 there, as a constant muscle does in the cosine.
    """
    check_similarity(kind)
    lengths = np.asarray(lengths)
    if lengths.ndim != 2:
        raise ValueError(f"muscle lengths must be a (frames, muscles) array, got shape {lengths.shape}")
    if segment_length < 1:
        raise ValueError(f"segment_length must be at least 1, got {segment_length}")
    n_segments = lengths.shape[0] // segment_length
    if n_segments < 1:
        raise ValueError(
            f"{lengths.shape[0]} frames are fewer than one segment of {segment_length} frames; "
            f"use at least {segment_length} steps"
        )
    used = lengths[: n_segments * segment_length]
    low = used.min(axis=0).astype(np.float32)
    span = (used.max(axis=0) - low).astype(np.float32)
    constant = span == 0
    span[constant] = 1.0  # normalizes to all zeros: similarity 0 with everything
    n_muscles = used.shape[1]
    still_norm = 1e-6 * math.sqrt(segment_length) if kind == "pearson" else 0.0
    total = np.zeros((n_muscles, n_muscles))
    chunk = np.empty((chunk_segments * segment_length, n_muscles), dtype=np.float32)
    # One BLAS thread: the float32 products below are then a function of the lengths alone. With
    # OpenBLAS's default of one thread per core they differed in the seventh digit between one
    # and two threads on a CPU that runs its Haswell kernel (docs/decisions.md, "The synergy
    # similarity on one BLAS thread"), and the analysis of seeds in worker processes, which
    # inherit another thread setting, then differed from the serial one.
    from threadpoolctl import threadpool_limits

    with threadpool_limits(limits=1):
        _accumulate(used, low, span, chunk, total, n_segments, segment_length, chunk_segments, kind, still_norm)
    similarity = total / n_segments
    similarity = 0.5 * (similarity + similarity.T)
    return similarity


def _accumulate(used, low, span, chunk, total, n_segments, segment_length, chunk_segments, kind, still_norm) -> None:
    """Add each segment's Gram matrix of normalized (and, for Pearson, centred) lengths to ``total``."""
    n_muscles = used.shape[1]
    for start in range(0, n_segments, chunk_segments):
        count = min(chunk_segments, n_segments - start)
        block = chunk[: count * segment_length]
        np.subtract(used[start * segment_length:(start + count) * segment_length], low, out=block)
        block /= span
        segments = block.reshape(count, segment_length, n_muscles)
        if kind == "pearson":
            segments -= segments.mean(axis=1, keepdims=True)
        norms = np.sqrt(np.einsum("slm,slm->sm", segments, segments))
        # segments that are all zero stay zero; a centred constant segment leaves float32 residue
        # around 1e-8 that the threshold keeps from being scaled up into noise
        still = norms <= still_norm
        np.divide(1.0, norms, out=norms, where=~still)
        norms[still] = 0.0
        segments *= norms[:, None, :]
        total += block.T @ block


def distance_matrix(similarity: np.ndarray) -> np.ndarray:
    """``D = max(1 - R, 0)`` with an exact zero diagonal (a muscle's distance to itself)."""
    distance = np.maximum(1.0 - similarity, 0.0)
    np.fill_diagonal(distance, 0.0)
    return distance
