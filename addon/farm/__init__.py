"""Farm rendering: the Open Job Description template of a comparison clip (pure Python)."""
