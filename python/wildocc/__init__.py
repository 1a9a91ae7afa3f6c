"""WildOcc Studio's engine from Python: occupancy grids, sequences, evaluation and ground truth.

A thin layer over the C++ core (the same code as the ``wildocc`` command line), on numpy arrays:

- ``read_labels(path)`` / ``write_labels(path, array)`` / ``read_masks(path)``: grid files in any
  format ``wildocc eval`` reads, as dense (X, Y, Z) uint8 arrays (0 empty, 255 ignore).
- ``Sequence(path)``: a RELLIS-3D sequence (or a dataset root with ``@split``) as a list of scans.
- ``evaluate(truth, pred, mask=None, variants=None)``: the figures of ``wildocc eval --json``.
- ``generate(sequence, out, config=None, **settings)``: ``wildocc generate``, cancellable by Ctrl+C.
- ``vote(points, labels, occupied_indices)``: the pipeline's KNN vote.
- ``Samples(source)``: OFFOcc's training samples; ``wildocc.torch.OccupancyDataset`` for PyTorch.

Errors are ``wildocc.DataError`` (a file or folder that cannot be used) or ``wildocc.Error``, with
the command line's one-line messages. ``import wildocc`` loads neither LibTorch, Qt nor VTK;
``import wildocc.torch`` imports torch. See docs/python.md.
"""

from ._wildocc import (  # noqa: F401
    DataError,
    Error,
    Samples,
    Sequence,
    evaluate,
    generate,
    read_labels,
    read_masks,
    vote,
    write_labels,
)

__all__ = ["DataError", "Error", "Samples", "Sequence", "evaluate", "generate", "read_labels", "read_masks",
           "vote", "write_labels"]
