"""ASP knowledge base (clingo), its SQLite journal, and prior beliefs from answer sets."""
