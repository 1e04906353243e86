# integration tests of the command-line tools
