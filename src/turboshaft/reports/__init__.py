"""Reports with figures (the package's matplotlib users besides ``commands``)."""
