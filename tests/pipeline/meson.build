test('pipeline', executable('test_pipeline', 'test_pipeline.c', dependencies : rw_test_dep),
     env : test_env, timeout : 120)
# issue 2's accuracy bars through the whole job: synth -> import -> SQLite
test('accuracy', executable('test_accuracy', 'test_accuracy.c',
                            dependencies : [rw_test_dep, sqlite_dep]),
     env : test_env, timeout : 300)
