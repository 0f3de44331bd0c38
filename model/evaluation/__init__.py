"""Ride evaluation: the ride measures, eq. 20, ISO 2631-1 comfort and the comparison cases."""
