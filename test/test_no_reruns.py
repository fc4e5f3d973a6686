"""No test is ever rerun: pytest-rerunfailures comes with colcon-core, and pytest.ini
switches it off (a flaky test is fixed at its cause, never retried)."""


def test_the_rerun_plugin_is_not_loaded(request):
    assert not request.config.pluginmanager.hasplugin("rerunfailures")
