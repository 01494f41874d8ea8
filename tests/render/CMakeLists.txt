# tests for render/ (added with the module)
