# tests for app/ (added with the module)
