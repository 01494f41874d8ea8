# tests for rl/ (added with the module)
