"""Plain-Python twins of the kernels: slow, written straight from the paper's
figures (and the book's pseudo-code), for testing and for benchmark ratios.
They take scripted experience: episode e starts at starts[e] and takes the
actions in actions[e] until the list or the episode ends."""
