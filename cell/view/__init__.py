"""cell.view"""
