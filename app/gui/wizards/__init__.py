"""The desktop application's wizards, one module each, and the page that runs a core job."""
