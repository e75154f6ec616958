[a, b], c
