# render/ — off-screen drawing (added with issue 4)
