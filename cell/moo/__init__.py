"""cell.moo"""
