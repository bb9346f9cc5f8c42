# dataset import and evaluation tools
