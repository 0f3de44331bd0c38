"""The workbench's infrastructure: validation, files and result sets, figures and PDF pages,
command-line helpers, signals, the memory guard and the Dask client."""
