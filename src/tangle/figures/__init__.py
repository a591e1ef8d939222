"""One module per figure. Figure code reads tables only; it never computes results."""
