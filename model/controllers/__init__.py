"""The controllers that close the loop on the plant: ABCF (the five fuzzy controllers) and the LQR."""
