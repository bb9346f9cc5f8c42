# populated by later issues
