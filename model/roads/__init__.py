"""Road profiles: the paper's square training road, sine, step, bump, ISO 8608 and CSV roads."""
